#include "studies/cluster.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "geometry/scene.hpp"
#include "studies/run.hpp"
#include "studies/scene_record.hpp"

#ifdef SLOSH_HAVE_MPI
#include <mpi.h>
#endif

namespace studies::cluster {

namespace {

using json = nlohmann::json;

int g_rank = 0, g_size = 1;
[[maybe_unused]] bool g_initialised = false;  // set and read only with MPI
bool g_finalised = false;

// The job and result messages (MPI only; a build without it has no workers).
[[maybe_unused]] json to_json(const Job& j) {
  return {{"scene_document", j.scene_document}, {"base_dir", j.base_dir}, {"out", j.out},
          {"scene_hash", j.scene_hash}, {"threads", j.threads}, {"snapshots", j.snapshots},
          {"snapshot_at", j.snapshot_at}};
}
[[maybe_unused]] json to_json(const JobResult& r) {
  return {{"status", r.status}, {"diagnosis", r.diagnosis}, {"error", r.error}, {"wall_seconds", r.wall_seconds},
          {"rank", r.rank}};
}
[[maybe_unused]] JobResult result_of(const json& j) {
  JobResult r;
  r.status = j.at("status").get<std::string>();
  r.diagnosis = j.at("diagnosis").get<std::string>();
  r.error = j.at("error").get<std::string>();
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.rank = j.at("rank").get<int>();
  return r;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// A job sent to this rank: the scene parsed from its document, checked
// against the hash rank 0 resolved it to, run into its folder.
[[maybe_unused]] JobResult run_here(const Job& job) {
  geometry::Scene scene;
  try {
    scene = geometry::parse_scene(YAML::Load(job.scene_document), job.base_dir);
    const std::string hash = scene_hash(scene);
    if (hash != job.scene_hash)
      throw std::runtime_error(fmt::format("rank {}: the scene resolves to {} here, {} on rank 0 (different files "
                                           "under {}? every rank must see the same filesystem)",
                                           g_rank, hash, job.scene_hash, job.base_dir));
  } catch (const std::exception& e) {
    JobResult r;
    r.rank = g_rank;
    r.error = one_line(e.what());
    return r;
  }
  RunOptions ro;
  ro.out = job.out;
  ro.progress = false;
  ro.snapshots = job.snapshots;
  ro.snapshot_at = job.snapshot_at;
  return run_job_here(scene, ro, job.threads);
}

#ifdef SLOSH_HAVE_MPI
enum Tag : int { kJob = 1, kStop = 2, kResult = 3 };

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}
std::string receive_text(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}
#endif

}  // namespace

JobResult run_job_here(const geometry::Scene& scene, const RunOptions& ro, int threads) {
  JobResult r;
  r.rank = g_rank;
  try {
    omp_set_num_threads(std::max(1, threads));
    const RunResult rr = run_scene(scene, ro);
    r.status = to_string(rr.status);
    r.diagnosis = rr.diagnosis;
    r.wall_seconds = rr.wall_seconds;
  } catch (const std::exception& e) {
    r.error = one_line(e.what());
  }
  return r;
}

bool built_with_mpi() {
#ifdef SLOSH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void init(int* argc, char*** argv) {
#ifdef SLOSH_HAVE_MPI
  // Only under a launcher (mpirun, srun): a plain `slosh` starts as fast as a
  // build without MPI, and MPI's own allocations stay out of the sanitizer
  // runs of the test suite.
  bool launched = false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK", "MPI_LOCALNRANKS"})
    launched = launched || std::getenv(v) != nullptr;
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_initialised = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void finalize() {
  if (g_finalised) return;
  g_finalised = true;
#ifdef SLOSH_HAVE_MPI
  if (!g_initialised) return;
  if (g_rank == 0)
    for (int r = 1; r < g_size; ++r) send_text("", r, kStop);
  MPI_Finalize();
#endif
}

int rank() { return g_rank; }
int size() { return g_size; }
bool farming() { return g_rank == 0 && g_size > 1; }

void serve() {
#ifdef SLOSH_HAVE_MPI
  while (true) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    const std::string text = receive_text(st);
    if (st.MPI_TAG == kStop) return;
    const json j = json::parse(text);
    Job job;
    job.scene_document = j.at("scene_document").get<std::string>();
    job.base_dir = j.at("base_dir").get<std::string>();
    job.out = j.at("out").get<std::string>();
    job.scene_hash = j.at("scene_hash").get<std::string>();
    job.threads = j.at("threads").get<int>();
    job.snapshots = j.at("snapshots").get<bool>();
    job.snapshot_at = j.at("snapshot_at").get<std::vector<double>>();
    send_text(to_json(run_here(job)).dump(), 0, kResult);
  }
#endif
}

namespace {

// One farm() call's jobs: its queue in dispatch order and its callbacks,
// which the pump calls on the main thread.
struct Batch {
  const std::vector<Job>* jobs = nullptr;
  std::deque<std::size_t> queue;
  const std::function<bool(std::size_t)>* start = nullptr;
  const std::function<JobResult(std::size_t)>* local = nullptr;
  const std::function<void(std::size_t, const JobResult&)>* done = nullptr;
  int outstanding = 0;   // jobs out at a slot
  std::optional<std::string> error;  // the first job that threw: dispatch no more
  bool complete = false; // set under the pump's mutex
};

// The dispatcher of rank 0: it hands the jobs of every open batch to the
// local slot (a thread that runs one job at a time) and to the other ranks,
// the batches in the order they were submitted, and calls each batch's
// start and done on the thread that runs it. Only that thread calls MPI
// (MPI_THREAD_FUNNELED). A plain farm() runs one for its own batch; under
// concurrently() one pump serves every task's batches.
class Pump {
 public:
  Pump() : slot_([this] { slot_loop(); }), remote_(static_cast<std::size_t>(g_size)) {}
  ~Pump() {
    {
      std::lock_guard<std::mutex> g(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    slot_.join();
  }
  Pump(const Pump&) = delete;
  Pump& operator=(const Pump&) = delete;

  // From any thread: the batch joins the queue; the caller waits with
  // wait() (a client thread) or runs the pump (the main thread).
  void submit(Batch* b) {
    {
      std::lock_guard<std::mutex> g(mu_);
      incoming_.push_back(b);
    }
    cv_.notify_all();
  }
  void wait(Batch* b) {
    std::unique_lock<std::mutex> g(mu_);
    cv_.wait(g, [&] { return b->complete; });
  }
  // The main thread: dispatch and collect until `finished` (checked under
  // the pump's mutex) holds.
  void run_until(const std::function<bool()>& finished) {
    while (true) {
      {
        std::lock_guard<std::mutex> g(mu_);
        for (Batch* b : incoming_) batches_.push_back(b);
        incoming_.clear();
        if (finished()) return;
      }
      bool idle = true;
      if (!local_busy()) {
        if (const auto j = next()) {
          std::lock_guard<std::mutex> g(mu_);
          local_job_ = *j;
          cv_.notify_all();
        }
      }
#ifdef SLOSH_HAVE_MPI
      for (int r = 1; r < g_size; ++r) {
        if (remote_[static_cast<std::size_t>(r)]) continue;
        const auto j = next();
        if (!j) break;
        send_text(to_json((*j->first->jobs)[j->second]).dump(), r, kJob);
        remote_[static_cast<std::size_t>(r)] = *j;
      }
#endif
      std::deque<std::pair<Slot, JobResult>> got;
      {
        std::lock_guard<std::mutex> g(mu_);
        got.swap(local_done_);
      }
      for (const auto& [j, r] : got) {
        finish(j, r);
        idle = false;
      }
#ifdef SLOSH_HAVE_MPI
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        const JobResult r = result_of(json::parse(receive_text(st)));
        auto& at = remote_[static_cast<std::size_t>(st.MPI_SOURCE)];
        const Slot j = *at;
        at.reset();
        finish(j, r);
        idle = false;
      }
#endif
      // Runs take seconds to hours: a few milliseconds' wait costs nothing;
      // a submission or a local result cuts it short.
      if (idle) {
        std::unique_lock<std::mutex> g(mu_);
        cv_.wait_for(g, std::chrono::milliseconds(5), [&] { return !incoming_.empty() || !local_done_.empty(); });
      }
    }
  }

 private:
  using Slot = std::pair<Batch*, std::size_t>;  // a batch and its job index

  bool local_busy() {
    std::lock_guard<std::mutex> g(mu_);
    return local_job_.has_value() || local_running_;
  }
  // The next job that its batch's start() accepts, batches in order.
  std::optional<Slot> next() {
    for (std::size_t q = 0; q < batches_.size();) {
      Batch* b = batches_[q];
      while (!b->error && !b->queue.empty()) {
        const std::size_t k = b->queue.front();
        b->queue.pop_front();
        if ((*b->start)(k)) {
          ++b->outstanding;
          return Slot{b, k};
        }
      }
      if (settle(b)) continue;  // removed: the same q is the next batch
      ++q;
    }
    return std::nullopt;
  }
  void finish(const Slot& j, const JobResult& r) {
    Batch* b = j.first;
    if (r.error.empty())
      (*b->done)(j.second, r);
    else if (!b->error)
      b->error = r.error;
    --b->outstanding;
    settle(b);
  }
  // A batch with nothing left to send and nothing out is complete: its
  // waiter is woken and it leaves the list. True when it left.
  bool settle(Batch* b) {
    if (b->outstanding > 0 || (!b->error && !b->queue.empty())) return false;
    {
      std::lock_guard<std::mutex> g(mu_);
      b->complete = true;
    }
    batches_.erase(std::find(batches_.begin(), batches_.end(), b));
    cv_.notify_all();
    return true;
  }
  void slot_loop() {
    while (true) {
      Slot j;
      {
        std::unique_lock<std::mutex> g(mu_);
        cv_.wait(g, [&] { return quit_ || local_job_.has_value(); });
        if (!local_job_) return;
        j = *local_job_;
        local_job_.reset();
        local_running_ = true;
      }
      JobResult r = (*j.first->local)(j.second);
      {
        std::lock_guard<std::mutex> g(mu_);
        local_done_.emplace_back(j, std::move(r));
        local_running_ = false;
      }
      cv_.notify_all();
    }
  }

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Batch*> incoming_;          // submitted, not yet seen by the pump
  std::deque<Batch*> batches_;           // the pump's own (main thread only)
  std::optional<Slot> local_job_;        // handed to the local slot
  bool local_running_ = false;
  std::deque<std::pair<Slot, JobResult>> local_done_;
  bool quit_ = false;
  std::thread slot_;
  std::vector<std::optional<Slot>> remote_;  // the job out at each rank (main thread only)
};

Pump* g_pump = nullptr;  // the pump of an open concurrently() (main thread's)
std::thread::id g_main_thread;

}  // namespace

void farm(const std::vector<Job>& jobs, const std::vector<std::size_t>& order,
          const std::function<bool(std::size_t)>& start, const std::function<JobResult(std::size_t)>& local,
          const std::function<void(std::size_t, const JobResult&)>& done) {
  Batch b;
  b.jobs = &jobs;
  b.queue.assign(order.begin(), order.end());
  b.start = &start;
  b.local = &local;
  b.done = &done;
  if (g_pump && std::this_thread::get_id() != g_main_thread) {
    // A task of concurrently(): the main thread's pump runs this batch
    // beside the other tasks' batches.
    g_pump->submit(&b);
    g_pump->wait(&b);
  } else {
    Pump pump;
    pump.submit(&b);
    pump.run_until([&] { return b.complete; });
  }
  if (b.error) throw std::runtime_error(*b.error);
}

namespace {

// Each task on a thread of its own, its exception kept in errors[k], and
// after_each called as it ends. A new thread starts with OpenMP's default
// thread count, not the one this rank was given (--threads, 1 under MPI).
std::vector<std::thread> start_threads(const std::vector<std::function<void()>>& tasks,
                                       std::vector<std::exception_ptr>& errors,
                                       const std::function<void()>& after_each) {
  const int omp_threads = omp_get_max_threads();
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < tasks.size(); ++k)
    // after_each by value: the caller's std::function may be a temporary.
    threads.emplace_back([&tasks, &errors, after_each, k, omp_threads] {
      omp_set_num_threads(omp_threads);
      try {
        tasks[k]();
      } catch (...) {
        errors[k] = std::current_exception();
      }
      if (after_each) after_each();
    });
  return threads;
}

// The first task's exception, in task order.
void rethrow_first(const std::vector<std::exception_ptr>& errors) {
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

void concurrently(const std::vector<std::function<void()>>& tasks) {
  std::vector<std::exception_ptr> errors(tasks.size());
  if (farming() && tasks.size() >= 2 && g_pump && std::this_thread::get_id() != g_main_thread) {
    // Nested, from a task of the open concurrently(): the sub-tasks as
    // threads too; the main thread's pump serves their batches beside the
    // others'. This thread waits for them.
    for (auto& t : start_threads(tasks, errors, {})) t.join();
    rethrow_first(errors);
    return;
  }
  if (!farming() || tasks.size() < 2 || g_pump) {
    // One rank (or already inside): the tasks in order, as a serial run does them.
    for (const auto& t : tasks) t();
    return;
  }
  Pump pump;
  g_pump = &pump;
  g_main_thread = std::this_thread::get_id();
  std::size_t running = tasks.size();
  std::mutex mu;
  std::vector<std::thread> threads = start_threads(tasks, errors, [&] {
    std::lock_guard<std::mutex> g(mu);
    --running;
  });
  pump.run_until([&] {
    std::lock_guard<std::mutex> g(mu);
    return running == 0;
  });
  for (auto& t : threads) t.join();
  g_pump = nullptr;
  rethrow_first(errors);
}

}  // namespace studies::cluster
