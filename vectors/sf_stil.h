/* sf_stil.h — a vector set as STIL (IEEE 1450-1999, the Standard Test Interface
 * Language testers read), and back (docs/vectors.md, "STIL").
 *
 * The STIL file holds the whole set: its meta.txt lines as header annotations, one
 * signal per port bit ("s_axis_a_tdata[63]" ... "s_axis_a_tdata[0]") plus clk, a
 * signal group per vector field (most significant bit first), all inputs and all
 * outputs as groups, one waveform table with the set's timing (clk: a return-to-zero
 * pulse P rising at CLK_RISE_PS; inputs: 0 / 1 / N (unknown) driven at DRIVE_PS; outputs:
 * L / H compared and X not compared, strobed at STROBE_PS), a pattern burst of one
 * pattern, and one V statement a cycle assigning every field group.
 *
 * The reader checks the file against exactly that shape (the subset of STIL this
 * project writes) and refuses anything else with "<file>:<line>: <problem>": statements
 * out of order, an unknown signal or group, a waveform character the table does not
 * define, a vector of the wrong length, a timing that disagrees with the annotations.
 * It is a separate parser from the writer, so reading a written file back and
 * comparing the result with the set tests both.
 */
#ifndef SF_STIL_H
#define SF_STIL_H

#include <stddef.h>

#include "sf_err.h"
#include "sf_vec.h"

/* Write the vector set in directory dir (checked first with sf_vec_read) to path. */
int sf_stil_write(const char *dir, const char *path, sf_err *err);

/* Check the STIL text buf (len bytes; name names it in messages). With out_dir, also
 * write the set it holds there (meta.txt, in.hex, exp.hex), checked with sf_vec_read;
 * *info (may be NULL) gets the set's figures. */
int sf_stil_parse(const char *name, const char *buf, size_t len, const char *out_dir, sf_vec_info *info,
                  sf_err *err);

/* sf_stil_parse on the file at path. */
int sf_stil_read(const char *path, const char *out_dir, sf_vec_info *info, sf_err *err);

#endif
