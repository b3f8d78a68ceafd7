/* frictris.h - the whole interface of frictris, one header per layer.
 *
 * frictris is the reference implementation of the friction Tetris model of
 * granular compaction (Ludewig, Dorbolo & Vandewalle).  The normative rules
 * are in spec/MODEL.md (R1-R15), the file formats in spec/FORMATS.md, the
 * analyses in spec/ANALYSIS.md.  Each layer is its own library; include only
 * the headers of the libraries you link:
 *
 *   frictris/common.h, model.h   libfrictris_model        libc, libm
 *   frictris/exact.h             libfrictris_exact        + GMP
 *   frictris/io.h                libfrictris_io
 *   frictris/analysis.h          libfrictris_analysis     + GSL
 *   frictris/render.h            libfrictris_render       + libpng
 *   frictris/conformance.h       libfrictris_conformance
 *
 * The conventions of the whole interface (names, lifetimes, argument order,
 * errors) are stated at the top of frictris/common.h.
 */
#ifndef FRICTRIS_H
#define FRICTRIS_H

#include "frictris/analysis.h"
#include "frictris/common.h"
#include "frictris/conformance.h"
#include "frictris/exact.h"
#include "frictris/io.h"
#include "frictris/model.h"
#include "frictris/render.h"
#include "frictris/version.h"

#endif /* FRICTRIS_H */
