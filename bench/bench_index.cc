// Benchmark: what indexing a video costs compared with only decoding it,
// measured in the same run on the same machine.
//
//   bench_index [VIDEO] [--camera TSAI.xml] [--model MODEL] [--repeat N] [--json]
//               [--jobs-videos N] [--large VIDEO] [--long 5,20,45]
//
// The stages below run on the CPUs the process may use: `taskset -c 0
// bench_index ...` gives the one-core figures, a plain run the pipelined ones
// (decoding in its own thread). Then, unless turned off with 0 or left out:
//  - --jobs-videos N (default 4): N copies of VIDEO indexed with --jobs 1 and
//    --jobs 2 (with actions); the speed-up of --jobs 2.
//  - --large VIDEO: `vidx index` of VIDEO and of the large one as child
//    processes, wall time and peak memory (maximum RSS, as /usr/bin/time -v).
//  - --long K,K,...: VIDEO concatenated K times (ffmpeg -f concat -c copy),
//    `vidx index` of each as a child process: peak memory against length.
//
// For each repetition it times (1) decode only (VideoSource, every frame),
// (2) decode + Tracker, (3) the whole `RunIndex` into a fresh SQLite index
// (decode, track, store) without action recognition, and (4) the same with
// sliding-window action recognition along every track (the default model, or
// --model). With --camera the tracker runs its best model (3-D dynamics, EKF)
// as `vidx index --camera` does. Reports medians, the ratios (2)/(1), (3)/(1)
// and (4)/(3) (what recognition costs), frames per second, and the tracker's
// own time per frame ((2) - (1)). The cost of recognition is given in wall
// time and in CPU time (user + system, all threads: OpenCV's own threads
// included), which a busy machine disturbs less.
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/child_process.h"
#include "db/index_db.h"
#include "indexer/indexer.h"
#include "indexer/video_source.h"
#include "recognizer/action_model.h"
#include "testing/temp_dir.h"
#include "tracker/tracker.h"

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

int64_t DecodeOnly(const std::string& path) {
  auto source = vidx::VideoSource::Open(path);
  if (!source.ok()) {
    std::cerr << "bench_index: " << path << ": " << source.status().message() << "\n";
    std::exit(1);
  }
  vidx::DecodedFrame frame;
  int64_t n = 0;
  while ((*source)->Read(&frame)) ++n;
  return n;
}

vidx::TrackerSetup g_setup;
vidx::IndexSetupFiles g_setup_files;

void DecodeAndTrack(const std::string& path) {
  auto source = vidx::VideoSource::Open(path);
  vidx::Tracker tracker{vidx::TrackerOptions{}, g_setup};
  vidx::DecodedFrame frame;
  while ((*source)->Read(&frame)) tracker.ProcessFrame(frame.bgr, frame.index, frame.timestamp_ms);
  tracker.Finish();
}

vidx::ActionModelSetup g_model;

void IndexIntoFreshDb(const std::string& path, bool recognize, int64_t* segments = nullptr) {
  static const vidx::testing::TempDir dir("bench_index");
  const std::string db_path = dir.File("index.db");
  std::filesystem::remove(db_path);
  auto db = vidx::IndexDb::Open(db_path);
  vidx::IndexOptions options;
  vidx::IndexSetupFiles files = g_setup_files;
  if (recognize) files.model = g_model;
  auto report = vidx::RunIndex(db->get(), {path}, {}, options, nullptr, nullptr, files);
  if (!report.ok() || report->Count(vidx::VideoOutcomeKind::kIndexed) != 1) {
    std::cerr << "bench_index: indexing failed\n";
    std::exit(1);
  }
  if (segments) *segments = report->videos.front().segments;
  db->reset();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db_path + suffix);
}

// CPU time of the process so far (user + system, every thread), s.
double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec / 1e6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Wall time of fn, s; its CPU time is added to *cpu when cpu is not null.
template <typename Fn>
double TimeIt(Fn fn, std::vector<double>* cpu = nullptr) {
  const double cpu_start = CpuSeconds();
  const auto start = Clock::now();
  fn();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (cpu) cpu->push_back(CpuSeconds() - cpu_start);
  return wall;
}

// CPUs this process may run on (taskset).
int UsableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return static_cast<int>(std::thread::hardware_concurrency());
  return CPU_COUNT(&set);
}

std::filesystem::path ScratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("vidx_bench_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::create_directories(dir);
  return dir;
}

// Wall time of indexing `paths` with `jobs` workers (with actions) into a fresh index.
double IndexBatch(const std::vector<std::string>& paths, int jobs) {
  const auto dir = ScratchDir("batch");
  const std::string db_path = dir / "batch.db";
  std::filesystem::remove(db_path);
  auto db = vidx::IndexDb::Open(db_path);
  vidx::IndexOptions options;
  options.jobs = jobs;
  vidx::IndexSetupFiles files = g_setup_files;
  files.model = g_model;
  const auto start = Clock::now();
  auto report = vidx::RunIndex(db->get(), paths, {}, options, nullptr, nullptr, files);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (!report.ok() || report->Count(vidx::VideoOutcomeKind::kIndexed) != static_cast<int64_t>(paths.size())) {
    std::cerr << "bench_index: batch indexing failed\n";
    std::exit(1);
  }
  db->reset();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db_path + suffix);
  return wall;
}

// --jobs 1 against --jobs 2 over `copies` copies of `video`.
void BenchJobs(const std::string& video, int copies, nlohmann::json* j) {
  const auto dir = ScratchDir("jobs");
  std::vector<std::string> paths;
  for (int i = 0; i < copies; ++i) {
    const auto path = dir / ("copy" + std::to_string(i) + std::filesystem::path(video).extension().string());
    std::filesystem::copy_file(video, path, std::filesystem::copy_options::overwrite_existing);
    paths.push_back(path);
  }
  const double one = IndexBatch(paths, 1);
  const double two = IndexBatch(paths, 2);
  std::filesystem::remove_all(dir);
  (*j)["jobs_videos"] = copies;
  (*j)["jobs1_s"] = one;
  (*j)["jobs2_s"] = two;
  (*j)["jobs2_speedup"] = one / two;
}

// `vidx index VIDEO` (with the bench's camera and model) as a child process.
vidx_bench::ChildRun IndexChild(const std::string& video, const std::string& model_path) {
  const auto dir = ScratchDir("child");
  const std::string db_path = dir / "child.db";
  std::vector<std::string> argv = {VIDX_CLI_PATH, "index", video, "--db", db_path, "--model", model_path};
  if (!g_setup_files.camera_path.empty()) {
    argv.push_back("--camera");
    argv.push_back(g_setup_files.camera_path);
  }
  const vidx_bench::ChildRun run = vidx_bench::RunChild(argv);
  std::filesystem::remove_all(dir);
  if (run.exit_code != 0) {
    std::cerr << "bench_index: vidx index " << video << " failed (exit " << run.exit_code << ")\n";
    std::exit(1);
  }
  return run;
}

// VIDEO concatenated `times` times without re-encoding.
std::string Concatenated(const std::string& video, int times) {
  const auto dir = ScratchDir("long");
  const auto list = dir / "list.txt";
  {
    std::ofstream out(list);
    for (int i = 0; i < times; ++i) out << "file '" << std::filesystem::absolute(video).string() << "'\n";
  }
  const std::string out = dir / ("x" + std::to_string(times) + std::filesystem::path(video).extension().string());
  const std::string command = "ffmpeg -v error -y -f concat -safe 0 -i '" + list.string() + "' -c copy '" + out + "'";
  if (!vidx_bench::RunShell(command)) {
    std::cerr << "bench_index: ffmpeg could not concatenate " << video << " (is ffmpeg installed?)\n";
    std::exit(1);
  }
  return out;
}

struct Spread {
  double median, min, max;
};

// Median, min and max of a[r] / b[r] over the repetitions r.
Spread RatioSpread(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> ratios;
  for (size_t r = 0; r < a.size(); ++r) ratios.push_back(a[r] / b[r]);
  return {Median(ratios), *std::min_element(ratios.begin(), ratios.end()),
          *std::max_element(ratios.begin(), ratios.end())};
}

// The benchmark's flags (the camera file goes to g_setup_files).
struct BenchFlags {
  std::string video = std::string(VIDX_SOURCE_DIR) + "/../shared/data/pets09-s2l1/vtest.avi";
  int repeat = 3;
  bool json = false;
  std::string model_path = VIDX_DEFAULT_MODEL_PATH;
  int jobs_videos = 4;
  std::string large;
  std::vector<int> long_times;
};

// Parses the command line into `f`; false after --help (printed).
bool ParseFlags(int argc, char** argv, BenchFlags* f) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      f->repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--camera" && i + 1 < argc)
      g_setup_files.camera_path = argv[++i];
    else if (a == "--model" && i + 1 < argc)
      f->model_path = argv[++i];
    else if (a == "--json")
      f->json = true;
    else if (a == "--jobs-videos" && i + 1 < argc)
      f->jobs_videos = std::max(0, std::atoi(argv[++i]));
    else if (a == "--large" && i + 1 < argc)
      f->large = argv[++i];
    else if (a == "--long" && i + 1 < argc) {
      std::stringstream list(argv[++i]);
      for (std::string k; std::getline(list, k, ',');) {
        if (std::atoi(k.c_str()) > 0) f->long_times.push_back(std::atoi(k.c_str()));
      }
    } else if (a == "--help") {
      std::cout << "usage: bench_index [VIDEO] [--camera TSAI.xml] [--model MODEL] [--repeat N] [--json]\n"
                   "                   [--jobs-videos N] [--large VIDEO] [--long K,K,...]\n";
      return false;
    } else
      f->video = a;
  }
  return true;
}

// The camera (when given) into g_setup and the action model into g_model;
// false with a message when one cannot be loaded.
bool LoadCameraAndModel(const std::string& model_path) {
  if (!g_setup_files.camera_path.empty()) {
    std::ifstream in(g_setup_files.camera_path);
    std::stringstream xml;
    xml << in.rdbuf();
    auto camera = vidx::Camera::FromTsaiXml(xml.str(), g_setup_files.camera_path);
    if (!camera.ok()) {
      std::cerr << "bench_index: " << camera.status().message() << "\n";
      return false;
    }
    g_setup.camera = *camera;
  }
  auto model = vidx::ReadActionModelFile(model_path);
  if (!model.ok()) {
    std::cerr << "bench_index: cannot load the action model " << model_path << " (give one with --model)\n";
    return false;
  }
  g_model.classifier = std::make_shared<vidx::WindowClassifier>(*model);
  g_model.description = model_path;
  return true;
}

// Stages (1)-(4), each timed f.repeat times: the medians, ratios and rates.
nlohmann::json MeasureStages(const BenchFlags& f) {
  const std::string& video = f.video;
  int64_t frames = 0, segments = 0;
  std::vector<double> decode, track, index, actions, decode_cpu, track_cpu, index_cpu, actions_cpu;
  for (int r = 0; r < f.repeat; ++r) {
    decode.push_back(TimeIt([&] { frames = DecodeOnly(video); }, &decode_cpu));
    track.push_back(TimeIt([&] { DecodeAndTrack(video); }, &track_cpu));
    index.push_back(TimeIt([&] { IndexIntoFreshDb(video, false); }, &index_cpu));
    actions.push_back(TimeIt([&] { IndexIntoFreshDb(video, true, &segments); }, &actions_cpu));
  }
  const double d = Median(decode), t = Median(track), x = Median(index), a = Median(actions);
  // The cost of recognition as the median of each repetition's own ratio:
  // the two runs of a repetition are back to back, so a slow spell of a
  // shared machine slows both.
  const Spread wall = RatioSpread(actions, index);
  const Spread cpu = RatioSpread(actions_cpu, index_cpu);
  const double tracker_ms = (t - d) / frames * 1000.0;
  // The same in CPU time, which a busy machine disturbs less.
  const double tracker_cpu_ms = (Median(track_cpu) - Median(decode_cpu)) / frames * 1000.0;
  return {{"video", video},
          {"camera", g_setup_files.camera_path},
          {"frames", frames},
          {"repeat", f.repeat},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"usable_cpus", UsableCpus()},
          {"actions_over_decode", a / d},
          {"decode_s", d},
          {"decode_track_s", t},
          {"index_s", x},
          {"index_actions_s", a},
          {"model", f.model_path},
          {"segments", segments},
          {"actions_over_index", wall.median},
          {"actions_over_index_min", wall.min},
          {"actions_over_index_max", wall.max},
          {"actions_over_index_cpu", cpu.median},
          {"actions_over_index_cpu_min", cpu.min},
          {"actions_over_index_cpu_max", cpu.max},
          {"index_cpu_s", Median(index_cpu)},
          {"index_actions_cpu_s", Median(actions_cpu)},
          {"track_over_decode", t / d},
          {"index_over_decode", x / d},
          {"decode_fps", frames / d},
          {"index_fps", frames / x},
          {"tracker_ms_per_frame", tracker_ms},
          {"decode_cpu_s", Median(decode_cpu)},
          {"decode_track_cpu_s", Median(track_cpu)},
          {"tracker_cpu_ms_per_frame", tracker_cpu_ms},
          {"actions_over_decode_cpu", Median(actions_cpu) / Median(decode_cpu)}};
}

// The scale runs into `j`: --jobs-videos, --large and --long.
void MeasureScale(const BenchFlags& f, nlohmann::json* j) {
  if (f.jobs_videos > 0) BenchJobs(f.video, f.jobs_videos, j);
  if (!f.large.empty()) {
    const vidx_bench::ChildRun original = IndexChild(f.video, f.model_path);
    const vidx_bench::ChildRun big = IndexChild(f.large, f.model_path);
    (*j)["large_video"] = f.large;
    (*j)["original_index_s"] = original.wall_s;
    (*j)["original_peak_mb"] = original.peak_mb;
    (*j)["large_index_s"] = big.wall_s;
    (*j)["large_peak_mb"] = big.peak_mb;
    (*j)["large_over_original"] = big.wall_s / original.wall_s;
  }
  for (int times : f.long_times) {
    const std::string path = Concatenated(f.video, times);
    const vidx_bench::ChildRun run = IndexChild(path, f.model_path);
    std::filesystem::remove(path);
    (*j)["long"].push_back({{"times", times}, {"index_s", run.wall_s}, {"peak_mb", run.peak_mb}});
  }
}

// The stages, one line each, from MeasureStages' figures.
void PrintStages(const BenchFlags& f, const nlohmann::json& j) {
  const int64_t frames = j["frames"].get<int64_t>(), segments = j["segments"].get<int64_t>();
  const double d = j["decode_s"].get<double>(), t = j["decode_track_s"].get<double>();
  const double x = j["index_s"].get<double>(), a = j["index_actions_s"].get<double>();
  const double decode_cpu = j["decode_cpu_s"].get<double>(), track_cpu = j["decode_track_cpu_s"].get<double>();
  const double index_cpu = j["index_cpu_s"].get<double>(), actions_cpu = j["index_actions_cpu_s"].get<double>();
  std::printf("video            %s (%lld frames)\n", f.video.c_str(), static_cast<long long>(frames));
  std::printf("camera           %s\n",
              g_setup_files.camera_path.empty() ? "none (2-D model)" : g_setup_files.camera_path.c_str());
  std::printf("CPUs             %d usable (%s)\n", UsableCpus(),
              UsableCpus() == 1 ? "one core: taskset" : "decoding pipelined in its own thread");
  std::printf("repetitions      %d (medians below)\n", f.repeat);
  std::printf("decode only      %7.2f s  %7.1f frames/s\n", d, frames / d);
  std::printf("decode + track   %7.2f s  %7.1f frames/s  %.2fx decode\n", t, frames / t, t / d);
  std::printf("vidx index       %7.2f s  %7.1f frames/s  %.2fx decode  (tracks only)\n", x, frames / x, x / d);
  std::printf("  + actions      %7.2f s  %7.1f frames/s  %.2fx decode  (%lld segments; the full index)\n", a,
              frames / a, a / d, static_cast<long long>(segments));
  std::printf("recognition cost %.2fx tracks only in wall time (median of the repetitions' own ratios; %.2f-%.2f)\n",
              j["actions_over_index"].get<double>(), j["actions_over_index_min"].get<double>(),
              j["actions_over_index_max"].get<double>());
  std::printf("                 %.2fx in CPU time (%.2f s against %.2f s; %.2f-%.2f)\n",
              j["actions_over_index_cpu"].get<double>(), actions_cpu, index_cpu,
              j["actions_over_index_cpu_min"].get<double>(), j["actions_over_index_cpu_max"].get<double>());
  std::printf("model            %s\n", f.model_path.c_str());
  std::printf("tracker alone    %7.2f ms per frame (excluding decoding); %.2f ms in CPU time\n",
              j["tracker_ms_per_frame"].get<double>(), j["tracker_cpu_ms_per_frame"].get<double>());
  std::printf("CPU time         decode %.2f s, decode + track %.2f s, full index %.2f s (%.2fx decode)\n", decode_cpu,
              track_cpu, actions_cpu, actions_cpu / decode_cpu);
}

// The scale runs' lines, for those that ran.
void PrintScale(const BenchFlags& f, const nlohmann::json& j) {
  if (j.contains("jobs2_speedup")) {
    std::printf("--jobs 2         %.2fx faster than --jobs 1 over %d copies (%.2f s against %.2f s, with actions)\n",
                j["jobs2_speedup"].get<double>(), f.jobs_videos, j["jobs2_s"].get<double>(),
                j["jobs1_s"].get<double>());
  }
  if (j.contains("large_video")) {
    std::printf("vidx index       %7.2f s, peak %5.0f MB  %s\n", j["original_index_s"].get<double>(),
                j["original_peak_mb"].get<double>(), f.video.c_str());
    std::printf("                 %7.2f s, peak %5.0f MB  %s: %.2fx the original's wall time\n",
                j["large_index_s"].get<double>(), j["large_peak_mb"].get<double>(), f.large.c_str(),
                j["large_over_original"].get<double>());
  }
  for (const auto& run : j.value("long", nlohmann::json::array())) {
    std::printf("%3dx the video   %7.2f s, peak %5.0f MB (vidx index, one process)\n", run["times"].get<int>(),
                run["index_s"].get<double>(), run["peak_mb"].get<double>());
  }
}

}  // namespace

int main(int argc, char** argv) {
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  BenchFlags f;
  if (!ParseFlags(argc, argv, &f)) return 0;
  if (!std::filesystem::exists(f.video)) {
    std::cerr << "bench_index: no video at " << f.video << " (give one as the first argument)\n";
    return 1;
  }
  if (!LoadCameraAndModel(f.model_path)) return 1;
  nlohmann::json j = MeasureStages(f);
  MeasureScale(f, &j);
  if (f.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  PrintStages(f, j);
  PrintScale(f, j);
  return 0;
}
