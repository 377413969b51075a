#pragma once
// The ranks of a run. Under an MPI launcher (mpirun, srun: it sets the rank environment) this is
// MPI_COMM_WORLD; otherwise, or in a build without MPI, one rank and every collective is the
// identity, so a serial run neither needs nor touches an MPI runtime. Only the collectives the
// decomposed time loop needs (parallel/decomposition.hpp), each named for what it does.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace perisif::par {

class Comm {
public:
    int rank() const { return rank_; }
    int size() const { return size_; }
    bool root() const { return rank_ == 0; }
    bool distributed() const { return size_ > 1; }

    /// Sum / max / min over the ranks (every rank gets the result).
    double sum(double x) const;
    long sum(long x) const;
    long max(long x) const;
    long min(long x) const;
    /// The root's bytes to every rank.
    void broadcast(void* data, std::size_t bytes) const;
    void broadcast(std::string& s) const;
    /// Each rank's bytes, concatenated in rank order, into `all` on the root (untouched
    /// elsewhere; its storage is reused from call to call), and on the root each rank's count
    /// into `sizes` if given.
    void gather(const std::vector<uint8_t>& mine, std::vector<uint8_t>& all,
                std::vector<std::size_t>* sizes = nullptr) const;
    /// Sends `send` to rank `to` and receives `recv.size()` doubles from rank `from` (either
    /// may be −1: none).
    void exchange(const std::vector<double>& send, int to, std::vector<double>& recv,
                  int from) const;
    /// Stops every rank at once (a rank that cannot go on while others wait in a collective).
    [[noreturn]] void abort(int status) const;

private:
    friend Comm& world();
    friend void init(int&, char**&);
    int rank_ = 0, size_ = 1;
};

/// What the other ranks throw when rank 0 refused its input (rank 0 reports it; every rank
/// exits with status 2).
struct RootFailed : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Runs fn on rank 0 only (what touches the run directory). An exception there is rethrown on
/// rank 0 and, as RootFailed with its message, on every other rank, so that all stop together.
template <class Fn>
void on_root(const Comm& c, Fn&& fn) {
    std::exception_ptr error;
    std::string message;
    if (c.root()) {
        try {
            fn();
        } catch (const std::exception& e) {
            error = std::current_exception();
            message = e.what();
            if (message.empty()) message = "error on rank 0";
        }
    }
    if (c.distributed()) c.broadcast(message);
    if (error) std::rethrow_exception(error);
    if (!message.empty()) throw RootFailed(message);
}

/// The run's ranks (one until init() found a launcher).
Comm& world();
/// Starts MPI when the process was started by an MPI launcher; call first in main().
void init(int& argc, char**& argv);
/// Ends MPI if init() started it (every rank, before returning from main()).
void finalize();
/// Whether this build can run on several ranks.
bool built_with_mpi();

} // namespace perisif::par
