#include "studies/cluster.hpp"

#include <omp.h>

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
bool g_initialised = false, g_finalised = false;

json to_json(const Job& j) {
  return {{"scene_document", j.scene_document}, {"base_dir", j.base_dir}, {"out", j.out},
          {"scene_hash", j.scene_hash}, {"threads", j.threads}, {"snapshots", j.snapshots},
          {"snapshot_at", j.snapshot_at}};
}
json to_json(const JobResult& r) {
  return {{"status", r.status}, {"diagnosis", r.diagnosis}, {"error", r.error}, {"wall_seconds", r.wall_seconds},
          {"rank", r.rank}};
}
JobResult result_of(const json& j) {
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
JobResult run_here(const Job& job) {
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

void farm(const std::vector<Job>& jobs, const std::vector<std::size_t>& order,
          const std::function<bool(std::size_t)>& start, const std::function<JobResult(std::size_t)>& local,
          const std::function<void(std::size_t, const JobResult&)>& done) {
  std::deque<std::size_t> queue(order.begin(), order.end());
  bool failed = false;
  // The local slot: a thread of rank 0 that runs one job at a time. Only
  // the main thread calls MPI (MPI_THREAD_FUNNELED).
  std::mutex mu;
  std::condition_variable cv;
  std::optional<std::size_t> local_job;
  std::deque<std::pair<std::size_t, JobResult>> local_done;
  bool local_busy = false, quit = false;
  std::thread slot([&] {
    while (true) {
      std::size_t k;
      {
        std::unique_lock<std::mutex> g(mu);
        cv.wait(g, [&] { return quit || local_job.has_value(); });
        if (!local_job) return;
        k = *local_job;
        local_job.reset();
      }
      JobResult r = local(k);
      std::lock_guard<std::mutex> g(mu);
      local_done.emplace_back(k, std::move(r));
    }
  });
  // Next job that start() accepts, or none.
  auto next = [&]() -> std::optional<std::size_t> {
    while (!failed && !queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      if (start(k)) return k;
    }
    return std::nullopt;
  };
  auto finish = [&](std::size_t k, const JobResult& r) {
    if (!r.error.empty()) failed = true;
    done(k, r);
  };
  std::vector<std::optional<std::size_t>> remote(static_cast<std::size_t>(g_size));  // job out at each rank
  int out = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> g(mu);
      if (!local_busy) {
        g.unlock();
        if (const auto k = next()) {
          g.lock();
          local_job = *k;
          local_busy = true;
          cv.notify_one();
        }
      }
    }
#ifdef SLOSH_HAVE_MPI
    for (int r = 1; r < g_size; ++r) {
      if (remote[static_cast<std::size_t>(r)]) continue;
      const auto k = next();
      if (!k) break;
      send_text(to_json(jobs[*k]).dump(), r, kJob);
      remote[static_cast<std::size_t>(r)] = *k;
      ++out;
    }
#endif
    bool idle = true;
    {
      std::deque<std::pair<std::size_t, JobResult>> got;
      {
        std::lock_guard<std::mutex> g(mu);
        got.swap(local_done);
        if (!got.empty()) local_busy = false;
      }
      for (const auto& [k, r] : got) {
        finish(k, r);
        idle = false;
      }
    }
#ifdef SLOSH_HAVE_MPI
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      const JobResult r = result_of(json::parse(receive_text(st)));
      auto& slot_job = remote[static_cast<std::size_t>(st.MPI_SOURCE)];
      const std::size_t k = *slot_job;
      slot_job.reset();
      --out;
      finish(k, r);
      idle = false;
    }
#endif
    bool local_running;
    {
      std::lock_guard<std::mutex> g(mu);
      local_running = local_busy;
    }
    if (!local_running && out == 0 && (failed || queue.empty())) break;
    // Runs take seconds to hours: a few milliseconds' poll costs nothing.
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  {
    std::lock_guard<std::mutex> g(mu);
    quit = true;
  }
  cv.notify_one();
  slot.join();
}

}  // namespace studies::cluster
