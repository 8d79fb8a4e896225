/* sf_json.h — writing the flat JSON reports of the programs (report.json, the
 * harness's --json): one object, one "key": value member a line, in order. */
#ifndef SF_JSON_H
#define SF_JSON_H

#include <stdio.h>

typedef struct sf_json {
    FILE *fp;
    int n; /* members written */
} sf_json;

void sf_json_begin(sf_json *j, FILE *fp);
void sf_json_str(sf_json *j, const char *key, const char *v);
void sf_json_int(sf_json *j, const char *key, long long v);
/* %.*f with the given decimals; a non-finite value is written as null. */
void sf_json_num(sf_json *j, const char *key, double v, int decimals);
void sf_json_bool(sf_json *j, const char *key, int v);
void sf_json_null(sf_json *j, const char *key);
/* An array of n integers. */
void sf_json_ints(sf_json *j, const char *key, const int *v, int n);
/* An array of n numbers, %.17g. */
void sf_json_nums(sf_json *j, const char *key, const double *v, int n);
void sf_json_end(sf_json *j);

#endif
