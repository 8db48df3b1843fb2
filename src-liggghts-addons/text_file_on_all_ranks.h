/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    Rank 0 reads a whole text file (a table) and broadcasts it: every rank
    gets the same text, or the same reason it could not be read, so that an
    error->all after it is safe. Used by fix swell/shrink and fix moisture.
------------------------------------------------------------------------- */

#ifndef SLAKING_TEXT_FILE_ON_ALL_RANKS_H
#define SLAKING_TEXT_FILE_ON_ALL_RANKS_H

#include <mpi.h>
#include <cstdio>
#include <string>
#include <sys/stat.h>

namespace SlakingFiles {

enum FileStatus { FILE_READ = 0, FILE_CANNOT_OPEN = -1, FILE_IS_DIRECTORY = -2, FILE_READ_FAILED = -3 };

inline FileStatus read_on_all_ranks(const char *filename, MPI_Comm world, std::string &text)
{
  int me = 0;
  MPI_Comm_rank(world, &me);
  text.clear();
  int length = FILE_CANNOT_OPEN;
  if (me == 0) {
    struct stat st;
    FILE *fp = fopen(filename, "r");
    if (fp && fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) length = FILE_IS_DIRECTORY;
    else if (fp) {
      char buf[4096];
      size_t n;
      while ((n = fread(buf, 1, sizeof(buf), fp)) > 0) text.append(buf, n);
      length = ferror(fp) ? FILE_READ_FAILED : static_cast<int>(text.size());
    }
    if (fp) fclose(fp);
  }
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  if (length < 0) return static_cast<FileStatus>(length);
  text.resize(length);
  if (length > 0) MPI_Bcast(&text[0], length, MPI_CHAR, 0, world);
  return FILE_READ;
}

// What went wrong, about `name` (e.g. "table file 'x.txt'"); "" when it was read.
inline std::string file_status_message(FileStatus status, const std::string &name)
{
  switch (status) {
    case FILE_IS_DIRECTORY: return name + " is a directory, not a file";
    case FILE_READ_FAILED:  return "cannot read " + name;
    case FILE_CANNOT_OPEN:  return "cannot open " + name;
    default:                return "";
  }
}

}  // namespace SlakingFiles

#endif
