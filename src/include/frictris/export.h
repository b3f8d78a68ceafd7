/* export.h - FT_EXPORT marks the functions of the installed interface.
 *
 * The libraries are built with hidden visibility (CMake's
 * C_VISIBILITY_PRESET hidden): only functions marked FT_EXPORT are in a
 * shared library's dynamic symbol table, so that the interface is exactly
 * what the installed headers declare.  The build defines FT_BUILDING_LIBRARY;
 * consumers see an empty FT_EXPORT. */
#ifndef FRICTRIS_EXPORT_H
#define FRICTRIS_EXPORT_H

#if defined(FT_BUILDING_LIBRARY) && defined(__GNUC__)
#define FT_EXPORT __attribute__((visibility("default")))
#else
#define FT_EXPORT
#endif

/* printf-style checking of a function's format argument, where the
 * compiler has it. */
#if defined(__GNUC__)
#define FT_PRINTF(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#define FT_PRINTF(fmt, first)
#endif

#endif /* FRICTRIS_EXPORT_H */
