// base::Comm over MPI (OpenMPI): the ranks of `mpirun -np R herd train` or `srun herd train`. Only
// tools/ links it, so the libraries below know the interface, not MPI.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "base/comm.h"

namespace mpi {

class MpiComm final : public base::Comm {
 public:
  // true when a launcher started this process as one of several ranks (mpirun, srun with PMI / PMIx)
  static bool launched();

  // MPI_Init_thread (funneled: MPI is called from the main thread only). A collective that waits more
  // than timeout_s seconds for the other ranks (a rank died or stopped answering) prints a message
  // naming the rank and the call and ends this process with exit code 3, which makes the launcher
  // end the others; timeout_s must be > 0
  MpiComm(int* argc, char*** argv, double timeout_s);
  ~MpiComm() override;  // MPI_Finalize
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  // fixed order: each rank owns one segment of x, receives every rank's copy of it (MPI_Alltoallv),
  // adds them in rank order, and every rank gets every summed segment back (MPI_Allgatherv): the
  // bytes of a ring allreduce, 2 (R - 1) / R of x per rank, with one order of the additions
  void allreduce_sum(std::span<float> x) override;
  void allreduce_sum(std::span<double> x) override;
  void allgather(std::span<const double> in, std::span<double> out) override;
  std::vector<std::string> allgather_bytes(const std::string& mine) override;
  std::vector<std::string> gather_bytes(const std::string& mine, int root) override;
  std::string broadcast_bytes(const std::string& bytes, int root) override;
  [[noreturn]] void abort(int code) override;
  Cost take_cost() override;
  double timeout() const { return timeout_s_; }

 private:
  template <class T>
  void sum_in_rank_order(std::span<T> x);
  friend struct Waiting;
  void watch();

  int rank_ = 0, size_ = 1;
  double timeout_s_;
  Cost cost_;
  // the watchdog: deadline (steady-clock ns, 0 while no collective waits) and the call that waits
  std::atomic<int64_t> deadline_{0};
  std::atomic<const char*> op_{""};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread watchdog_;
};

}  // namespace mpi
