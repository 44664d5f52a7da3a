// The ranks of a data-parallel run and their collectives. Every call is collective: all ranks make the
// same calls in the same order. Sums are added in rank order (rank 0 + rank 1 + ...), so every rank
// gets the same bits whatever the transport; one process is base::SingleComm (the identity).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace base {

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // x = the sum over the ranks of each rank's x, added in rank order; identical on every rank
  virtual void allreduce_sum(std::span<float> x) = 0;
  virtual void allreduce_sum(std::span<double> x) = 0;
  // out (size() x in.size()) = every rank's in, in rank order; in has the same length on every rank
  virtual void allgather(std::span<const double> in, std::span<double> out) = 0;
  // every rank's bytes, in rank order (any length per rank)
  virtual std::vector<std::string> allgather_bytes(const std::string& mine) = 0;
  // on root: every rank's bytes in rank order; elsewhere: empty
  virtual std::vector<std::string> gather_bytes(const std::string& mine, int root) = 0;
  // root's bytes on every rank
  virtual std::string broadcast_bytes(const std::string& bytes, int root) = 0;
  // ends every rank at once (a failure only this rank saw): does not return
  [[noreturn]] virtual void abort(int code) = 0;
  // seconds and bytes spent in collectives since the last call (the train log's allreduce cost)
  struct Cost {
    double seconds = 0;
    double bytes = 0;   // the payload handed to the collectives
    int64_t calls = 0;
  };
  virtual Cost take_cost() = 0;
};

// one process: every collective is the identity
class SingleComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void allreduce_sum(std::span<float>) override {}
  void allreduce_sum(std::span<double>) override {}
  void allgather(std::span<const double> in, std::span<double> out) override;
  std::vector<std::string> allgather_bytes(const std::string& mine) override { return {mine}; }
  std::vector<std::string> gather_bytes(const std::string& mine, int) override { return {mine}; }
  std::string broadcast_bytes(const std::string& bytes, int) override { return bytes; }
  [[noreturn]] void abort(int code) override;
  Cost take_cost() override { return {}; }
};

// true when c is absent or one rank: callers keep their single-process path bit for bit
inline bool single(const Comm* c) { return c == nullptr || c->size() == 1; }

}  // namespace base
