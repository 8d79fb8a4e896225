/* sf_json.c — the flat JSON writer (see sf_json.h). */
#include "sf_json.h"

#include <math.h>

void sf_json_begin(sf_json *j, FILE *fp)
{
    j->fp = fp;
    j->n = 0;
    fputs("{\n", fp);
}

static void key(sf_json *j, const char *k)
{
    fprintf(j->fp, "%s  ", j->n++ ? ",\n" : "");
    fputc('"', j->fp);
    fputs(k, j->fp);
    fputs("\": ", j->fp);
}

static void string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

void sf_json_str(sf_json *j, const char *k, const char *v)
{
    key(j, k);
    string(j->fp, v);
}

void sf_json_int(sf_json *j, const char *k, long long v)
{
    key(j, k);
    fprintf(j->fp, "%lld", v);
}

void sf_json_num(sf_json *j, const char *k, double v, int decimals)
{
    key(j, k);
    if (isfinite(v))
        fprintf(j->fp, "%.*f", decimals, v);
    else
        fputs("null", j->fp);
}

void sf_json_bool(sf_json *j, const char *k, int v)
{
    key(j, k);
    fputs(v ? "true" : "false", j->fp);
}

void sf_json_null(sf_json *j, const char *k)
{
    key(j, k);
    fputs("null", j->fp);
}

void sf_json_ints(sf_json *j, const char *k, const int *v, int n)
{
    key(j, k);
    fputc('[', j->fp);
    for (int i = 0; i < n; i++)
        fprintf(j->fp, "%s%d", i ? ", " : "", v[i]);
    fputc(']', j->fp);
}

void sf_json_nums(sf_json *j, const char *k, const double *v, int n)
{
    key(j, k);
    fputc('[', j->fp);
    for (int i = 0; i < n; i++)
        fprintf(j->fp, "%s%.17g", i ? ", " : "", v[i]);
    fputc(']', j->fp);
}

void sf_json_end(sf_json *j) { fputs("\n}\n", j->fp); }
