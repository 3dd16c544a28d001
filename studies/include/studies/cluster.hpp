#pragma once
#include <functional>
#include <string>
#include <vector>
#include "geometry/scene.hpp"
#include "studies/run.hpp"

// Studies over MPI ranks (docs/cluster.md). The interface is MPI-free; a
// build without MPI (SLOSH_MPI=OFF, or no MPI found) is one rank of one.
//
// Rank 0 owns the study: its lock, resolution, journal, summaries and every
// decision. It runs cases itself on one local slot and farms the rest to
// the other ranks, one case at a time each (dynamic scheduling: a rank that
// finishes takes the next case; the costliest first). A case's folder is
// written by the rank that runs it, through the same staged publish as a
// serial run, so outputs and the journal must sit on a filesystem every
// rank sees.
namespace studies::cluster {

bool built_with_mpi();

// Called once by main before anything else: MPI_Init_thread (funnelled: only
// the main thread of each rank calls MPI) when built with MPI.
void init(int* argc, char*** argv);
// Rank 0 tells every worker to stop; then MPI_Finalize. Every rank calls it
// once, at exit.
void finalize();

int rank();
int size();
// Whether this process is rank 0 of several.
bool farming();

// Ranks > 0: run the jobs rank 0 sends until it says stop.
void serve();

// One run for a worker: the resolved scene as a YAML document (overrides
// applied), the folder its relative paths resolve from, the output folder,
// the scene hash the worker must resolve it to, and its OpenMP threads.
struct Job {
  std::string scene_document, base_dir, out, scene_hash;
  int threads = 1;
  bool snapshots = true;             // RunOptions::snapshots
  std::vector<double> snapshot_at;   // RunOptions::snapshot_at
};
struct JobResult {
  std::string status;      // completed | unstable; empty when it threw
  std::string diagnosis;   // when unstable
  std::string error;       // when it threw: one line
  double wall_seconds = 0.0;
  int rank = 0;            // who ran it
};

// A scene run here into ro.out at `threads` OpenMP threads (of the calling
// thread), as a job's result: what every slot, local or remote, does.
JobResult run_job_here(const geometry::Scene& scene, const RunOptions& ro, int threads);

// Rank 0: run jobs[order[0]], jobs[order[1]], ... over the local slot
// (local(k) on a thread of this process) and every other rank. start(k) is
// called on the main thread just before job k goes out (false: skip it);
// done(k, result) on the main thread as each finishes, in completion order.
// A job that throws (result.error) stops dispatching: the jobs already out
// are waited for (done is called for those that finish), then farm throws
// std::runtime_error with the first error.
// Inside concurrently() farm may be called from any of its tasks: each
// call's jobs join the one queue (calls in the order they came), and the
// call returns when its own jobs are done.
void farm(const std::vector<Job>& jobs, const std::vector<std::size_t>& order,
          const std::function<bool(std::size_t)>& start, const std::function<JobResult(std::size_t)>& local,
          const std::function<void(std::size_t, const JobResult&)>& done);

// Rank 0 with other ranks to farm to: every task on its own thread at once,
// while this (the main) thread dispatches the jobs their farm() calls send,
// so independent searches share the ranks. A nested call from one of those
// tasks: its tasks on their own threads too, their jobs in the same queue.
// One rank: the tasks in order on this thread, as a serial run does them. Tasks must be
// independent of each other's timing for the answer to be the same either
// way. The first task's exception (in task order) is rethrown after all end.
void concurrently(const std::vector<std::function<void()>>& tasks);

}  // namespace studies::cluster
