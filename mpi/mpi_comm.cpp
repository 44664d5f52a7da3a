// MPI collectives with a fixed order of additions and a watchdog on every wait.
#include "mpi/mpi_comm.h"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mpi {

namespace {

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

MPI_Datatype type_of(float) { return MPI_FLOAT; }
MPI_Datatype type_of(double) { return MPI_DOUBLE; }

// [begin, end) of segment s when n entries are cut into r nearly equal ranges
int segment_begin(int n, int r, int s) { return int(int64_t(n) * s / r); }

int checked_count(size_t n, const char* what) {
  if (n > size_t(std::numeric_limits<int>::max()))
    throw std::length_error(std::string("mpi::MpiComm: ") + what + " of " + std::to_string(n) + " entries (MPI counts are int)");
  return int(n);
}

}  // namespace

// one collective: arms the watchdog, times the call, counts the payload
struct Waiting {
  Waiting(MpiComm& c, const char* op, double bytes) : c(c), t0(now_ns()) {
    c.op_.store(op);
    c.deadline_.store(t0 + int64_t(c.timeout_s_ * 1e9));
    c.cost_.bytes += bytes;
    c.cost_.calls += 1;
  }
  ~Waiting() {
    c.deadline_.store(0);
    c.cost_.seconds += double(now_ns() - t0) * 1e-9;
  }
  MpiComm& c;
  int64_t t0;
};

bool MpiComm::launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

MpiComm::MpiComm(int* argc, char*** argv, double timeout_s) : timeout_s_(timeout_s) {
  if (!(timeout_s > 0)) throw std::invalid_argument("flag --mpi_timeout = " + std::to_string(timeout_s) + ": must be > 0 seconds");
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  watchdog_ = std::thread([this] { watch(); });
}

MpiComm::~MpiComm() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  watchdog_.join();
  MPI_Finalize();
}

void MpiComm::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    const int64_t d = deadline_.load();
    if (stop_ || d == 0 || now_ns() < d) continue;
    std::fprintf(stderr,
                 "herd: rank %d of %d: no answer from the other ranks for %.0f s in %s (--mpi_timeout): a rank died "
                 "or stopped answering; ending the run (the newest checkpoint is kept)\n",
                 rank_, size_, timeout_s_, op_.load());
    std::fflush(stderr);
    std::_Exit(3);
  }
}

template <class T>
void MpiComm::sum_in_rank_order(std::span<T> x) {
  const int n = checked_count(x.size(), "an allreduce");
  const MPI_Datatype type = type_of(T{});
  Waiting w(*this, "an allreduce", double(x.size_bytes()));
  if (size_ == 1) return;
  const int R = size_, mine0 = segment_begin(n, R, rank_), len = segment_begin(n, R, rank_ + 1) - mine0;
  std::vector<int> send_counts(R), send_displs(R), recv_counts(R, len), recv_displs(R);
  for (int s = 0; s < R; ++s) {
    send_displs[s] = segment_begin(n, R, s);
    send_counts[s] = segment_begin(n, R, s + 1) - send_displs[s];
    recv_displs[s] = s * len;
  }
  std::vector<T> copies(static_cast<size_t>(R) * static_cast<size_t>(len)), seg(static_cast<size_t>(len));
  MPI_Alltoallv(x.data(), send_counts.data(), send_displs.data(), type, copies.data(), recv_counts.data(),
                recv_displs.data(), type, MPI_COMM_WORLD);
  // rank 0's copy + rank 1's + ... in that order
  for (int i = 0; i < len; ++i) {
    T acc = copies[size_t(i)];
    for (int q = 1; q < R; ++q) acc += copies[size_t(q) * len + i];
    seg[size_t(i)] = acc;
  }
  MPI_Allgatherv(seg.data(), len, type, x.data(), send_counts.data(), send_displs.data(), type, MPI_COMM_WORLD);
}

void MpiComm::allreduce_sum(std::span<float> x) { sum_in_rank_order(x); }
void MpiComm::allreduce_sum(std::span<double> x) { sum_in_rank_order(x); }

void MpiComm::allgather(std::span<const double> in, std::span<double> out) {
  if (out.size() != in.size() * size_t(size_))
    throw std::invalid_argument("mpi::MpiComm::allgather: output of " + std::to_string(out.size()) + " for " +
                                std::to_string(size_) + " x " + std::to_string(in.size()));
  const int n = checked_count(in.size(), "an allgather");
  Waiting w(*this, "an allgather", double(in.size_bytes()));
  MPI_Allgather(in.data(), n, MPI_DOUBLE, out.data(), n, MPI_DOUBLE, MPI_COMM_WORLD);
}

std::vector<std::string> MpiComm::allgather_bytes(const std::string& mine) {
  const int n = checked_count(mine.size(), "a byte allgather");
  Waiting w(*this, "a byte allgather", double(mine.size()));
  std::vector<int> counts(size_), displs(size_);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int64_t total = 0;
  for (int q = 0; q < size_; ++q) displs[q] = checked_count(size_t(total), "a byte allgather"), total += counts[q];
  std::string all(size_t(total), '\0');
  MPI_Allgatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, MPI_COMM_WORLD);
  std::vector<std::string> out(size_);
  for (int q = 0; q < size_; ++q) out[q] = all.substr(size_t(displs[q]), size_t(counts[q]));
  return out;
}

std::vector<std::string> MpiComm::gather_bytes(const std::string& mine, int root) {
  const int n = checked_count(mine.size(), "a byte gather");
  Waiting w(*this, "a byte gather", double(mine.size()));
  std::vector<int> counts(size_), displs(size_);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD);
  int64_t total = 0;
  if (rank_ == root)
    for (int q = 0; q < size_; ++q) displs[q] = checked_count(size_t(total), "a byte gather"), total += counts[q];
  std::string all(size_t(total), '\0');
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, root, MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank_ == root)
    for (int q = 0; q < size_; ++q) out.push_back(all.substr(size_t(displs[q]), size_t(counts[q])));
  return out;
}

std::string MpiComm::broadcast_bytes(const std::string& bytes, int root) {
  Waiting w(*this, "a broadcast", double(bytes.size()));
  int64_t n = int64_t(bytes.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, root, MPI_COMM_WORLD);
  std::string out = rank_ == root ? bytes : std::string(size_t(n), '\0');
  MPI_Bcast(out.data(), checked_count(size_t(n), "a broadcast"), MPI_CHAR, root, MPI_COMM_WORLD);
  return out;
}

void MpiComm::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

base::Comm::Cost MpiComm::take_cost() {
  const Cost c = cost_;
  cost_ = {};
  return c;
}

}  // namespace mpi
