#include "parallel/comm.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#ifdef PERISIF_WITH_MPI
#include <mpi.h>
#endif

namespace perisif::par {
namespace {

Comm g_world;
bool g_started = false;

/// An MPI launcher leaves its rank in the environment: Open MPI's mpirun, PMIx (Slurm's srun
/// with --mpi=pmix) and the PMI-1/2 launchers (MPICH's hydra, srun --mpi=pmi2).
bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

} // namespace

Comm& world() {
    return g_world;
}

bool built_with_mpi() {
#ifdef PERISIF_WITH_MPI
    return true;
#else
    return false;
#endif
}

void init(int& argc, char**& argv) {
#ifdef PERISIF_WITH_MPI
    if (!launched_by_mpi()) return;
    int provided = 0;
    // Only the main thread calls MPI (OpenMP regions never do).
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    g_started = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &g_world.size_);
#else
    (void)argc, (void)argv;
#endif
}

void finalize() {
#ifdef PERISIF_WITH_MPI
    if (g_started) MPI_Finalize();
    g_started = false;
#endif
}

#ifdef PERISIF_WITH_MPI
namespace {
/// One value reduced over the ranks, every rank getting the result.
template <class T>
T allreduce(T x, MPI_Datatype type, MPI_Op op, int size) {
    if (size > 1) MPI_Allreduce(MPI_IN_PLACE, &x, 1, type, op, MPI_COMM_WORLD);
    return x;
}
} // namespace

double Comm::sum(double x) const { return allreduce(x, MPI_DOUBLE, MPI_SUM, size_); }
long Comm::sum(long x) const { return allreduce(x, MPI_LONG, MPI_SUM, size_); }
long Comm::max(long x) const { return allreduce(x, MPI_LONG, MPI_MAX, size_); }
long Comm::min(long x) const { return allreduce(x, MPI_LONG, MPI_MIN, size_); }
void Comm::broadcast(void* data, std::size_t bytes) const {
    if (size_ > 1) MPI_Bcast(data, int(bytes), MPI_BYTE, 0, MPI_COMM_WORLD);
}
void Comm::broadcast(std::string& s) const {
    if (size_ == 1) return;
    unsigned long n = s.size();
    broadcast(&n, sizeof n);
    s.resize(n);
    if (n) broadcast(s.data(), n);
}
void Comm::gather(const std::vector<uint8_t>& mine, std::vector<uint8_t>& all,
                  std::vector<std::size_t>* sizes) const {
    if (size_ == 1) {
        all = mine;
        if (sizes) sizes->assign(1, mine.size());
        return;
    }
    // Counts go as bytes in int: a gathered block over 2 GiB would need MPI 4's large counts.
    if (mine.size() > (1ul << 31) - 1) throw std::runtime_error("a rank's gathered block exceeds 2 GiB");
    int n = int(mine.size());
    std::vector<int> counts(size_), displs(size_);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (root()) {
        long total = 0;
        for (int r = 0; r < size_; ++r) {
            displs[r] = int(total);
            total += counts[r];
        }
        if (total > (1l << 31) - 1) throw std::runtime_error("the gathered state exceeds 2 GiB");
        all.resize(std::size_t(total));
        if (sizes) sizes->assign(counts.begin(), counts.end());
    }
    MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0,
                MPI_COMM_WORLD);
}
void Comm::exchange(const std::vector<double>& send, int to, std::vector<double>& recv,
                    int from) const {
    MPI_Sendrecv(send.data(), to >= 0 ? int(send.size()) : 0, MPI_DOUBLE,
                 to >= 0 ? to : MPI_PROC_NULL, 0, recv.data(), from >= 0 ? int(recv.size()) : 0,
                 MPI_DOUBLE, from >= 0 ? from : MPI_PROC_NULL, 0, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
}
void Comm::abort(int status) const {
    if (g_started) MPI_Abort(MPI_COMM_WORLD, status);
    std::exit(status);
}
#else
double Comm::sum(double x) const { return x; }
long Comm::sum(long x) const { return x; }
long Comm::max(long x) const { return x; }
long Comm::min(long x) const { return x; }
void Comm::broadcast(void*, std::size_t) const {}
void Comm::broadcast(std::string&) const {}
void Comm::gather(const std::vector<uint8_t>& mine, std::vector<uint8_t>& all,
                  std::vector<std::size_t>* sizes) const {
    all = mine;
    if (sizes) sizes->assign(1, mine.size());
}
void Comm::exchange(const std::vector<double>&, int, std::vector<double>&, int) const {
    throw std::logic_error("halo exchange on one rank");
}
void Comm::abort(int status) const { std::exit(status); }
#endif

} // namespace perisif::par
