// The two things every part of fieldray-mpi runs inside (docs/design.md §12): the MPI session,
// and stages, each of which ends in an agreement so that a failing rank stops every rank.
#pragma once

#include <mpi.h>

#include <cstdio>
#include <new>
#include <string>

#include "fieldray/util/error.h"

namespace fieldray::mpi {

/// MPI_Init … MPI_Finalize (funneled: only the main thread calls MPI; TBB's threads trace).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// Runs one stage on every rank, then agrees: the job goes on only if every rank succeeded;
/// otherwise rank 0 prints the first failing rank's message and every rank gets the status.
class Stages {
 public:
  /// Thrown inside a stage by a nested stage that failed: its message is printed already, and
  /// every rank throws it (the nested stage agreed), so the outer stage only passes the status.
  struct Reported {
    int status;
  };

  explicit Stages(const MpiSession& mpi) : mpi_(mpi) {}
  template <class Fn>
  int run(Fn&& fn) {
    int status = 0;
    std::string message;
    bool reported = false;
    try {
      fn();
    } catch (const Reported& r) {
      status = r.status, reported = true;
    } catch (const InputError& e) {
      status = 2, message = e.what();
    } catch (const std::bad_alloc&) {
      status = 2, message = "out of memory on rank " + std::to_string(mpi_.rank()) +
                            " (a smaller image, or more ranks for the data)";
    } catch (const std::exception& e) {
      status = 1, message = std::string("internal: ") + e.what();
    }
    int worst = 0;
    MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (worst == 0) return 0;
    // The first failing rank's message reaches rank 0.
    const int mine = status ? mpi_.rank() : mpi_.size();
    int first = 0;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first != 0 && mpi_.rank() == first) {
      const int length = int(message.size());
      MPI_Send(&length, 1, MPI_INT, 0, 1, MPI_COMM_WORLD);
      MPI_Send(message.data(), length, MPI_CHAR, 0, 2, MPI_COMM_WORLD);
    }
    if (mpi_.rank() == 0 && !(first == 0 && reported)) {
      if (first != 0) {
        int length = 0;
        MPI_Recv(&length, 1, MPI_INT, first, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        message.resize(std::size_t(length));
        MPI_Recv(message.data(), length, MPI_CHAR, first, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      std::fprintf(stderr, "fieldray: error: %s%s\n",
                   first != 0 ? ("rank " + std::to_string(first) + ": ").c_str() : "",
                   message.c_str());
    }
    return worst;
  }

 private:
  const MpiSession& mpi_;
};

}  // namespace fieldray::mpi
