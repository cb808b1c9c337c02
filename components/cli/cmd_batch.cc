// devre batch: a test campaign (components/campaign, docs/CAMPAIGNS.md). --jobs workers, each a
// `devre run SCENARIO --serve --clock lockstep` on a domain of its own, run the runs one after
// another, each in its directory runs/K with its overrides.yaml (what `devre run --overrides`
// would run), keeping their participants from run to run; when a run ends its recording of the
// criteria's topics is judged here and its result.json written; the summary is made from the
// results.

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "batch_slurm.h"
#include "batch_workers.h"
#include "campaign/campaign.h"
#include "campaign/summary.h"
#include "commands.h"
#include "contract.h"
#include "devre/runtime/host.h"
#include "devre/runtime/topics.h"
#include "recorder/decoded.h"
#include "registry.h"

namespace devre::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The instance a campaign adds to each run: it records what the criteria read.
constexpr const char* kRecorderName = "campaign_recorder";

std::string regex_of(const std::vector<std::string>& topics) {
  std::string r = "^(";
  for (std::size_t i = 0; i < topics.size(); ++i) r += (i ? "|" : "") + topics[i];
  return r + ")$";
}

// The run's scenario, as `devre run` will read it: the campaign's draws and the recorder.
campaign::Run resolve(const campaign::Campaign& c, std::uint64_t k, const std::string& record_topics) {
  campaign::Run run = c.draw(k);
  YAML::Node rec(YAML::NodeType::Map);
  rec["kind"] = "recorder";
  rec["output"] = "run.mcap";
  rec["topics"] = record_topics;
  run.overrides.set.emplace_back(std::string("components.") + kRecorderName, rec);
  return run;
}

// A run's scenario checked as `devre run` will check it, an error about a drawn value or fault
// told at the campaign's line for it. Throws ConfigError.
void check_run(const campaign::Campaign& c, const campaign::Run& run, std::size_t scenario_faults) {
  try {
    auto s = Scenario::load(c.scenario(), builtin_registry(), run.overrides);
    if (s->instance(kRecorderName) == nullptr) throw ConfigError(c.file().string(), 1, 1, "", "no recorder");
    instantiate(*s, builtin_registry(), {});
  } catch (const ConfigError& e) {
    const std::string& key = e.key();
    // The scenario's problem without its position: the campaign's line is the one to fix.
    std::string problem = e.what();
    if (const auto at = problem.find(key + ": "); !key.empty() && at != std::string::npos) {
      problem = key + ": " + problem.substr(at + key.size() + 2);
    }
    for (std::size_t i = 0; i < c.varied().size(); ++i) {
      const auto& v = c.varied()[i];
      if (key == v.key || key.rfind(v.key + ".", 0) == 0) {
        v.at.fail("", "run " + std::to_string(run.index) + " draws " + campaign::to_string(run.values[i].second) +
                          ", which the scenario refuses: " + problem);
      }
    }
    if (key.rfind("faults[", 0) == 0 || key.rfind("faults.", 0) == 0) {
      const std::size_t n = std::strtoul(key.c_str() + 7, nullptr, 10);
      if (n >= scenario_faults && n - scenario_faults < run.faults.size()) {
        c.faults()[run.faults[n - scenario_faults]].at.fail(
            "", "run " + std::to_string(run.index) + " draws a fault the scenario refuses: " + problem);
      }
    }
    throw;
  }
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// Judges one finished run from its recording.
campaign::RunResult judge(const campaign::Campaign& c, const campaign::Run& run, const fs::path& dir, int exit_code,
                          double wall_s) {
  campaign::RunResult r;
  r.index = run.index;
  r.seed = run.seed;
  for (const auto& [k, v] : run.values) r.values.emplace_back(k, campaign::to_string(v));
  for (const auto& f : run.overrides.faults) {
    YAML::Emitter e;
    e << YAML::Flow << f;
    r.faults.emplace_back(e.c_str());
  }
  r.exit_code = exit_code;
  r.wall_s = wall_s;
  if (exit_code != 0) r.error = "devre run exited " + std::to_string(exit_code) + ": " + last_line(dir / "run.log");
  campaign::Judge judge(c.criteria());
  const auto wanted = c.topics();
  const std::set<std::string> topics(wanted.begin(), wanted.end());
  const fs::path file = dir / "run.mcap";
  double last_t = 0;
  double next_track = 0;
  if (fs::exists(file)) {
    try {
      mcap::Decoders d(file.string());
      mcap::Reader::scan(file.string(), mcap::callbacks(d, [&](const mcap::Message& m) {
        const std::string& topic = d.channel_of(m.channel_id).topic;
        const double t = static_cast<double>(m.log_time_ns) * 1e-9;  // lockstep: the scenario clock
        last_t = std::max(last_t, t);
        const bool nav = topic == topics::kNavState.info.name;
        if (topics.count(topic) == 0 && !(nav && t >= next_track)) return;
        const auto decoded = d.decode(m);
        if (topics.count(topic) != 0) judge.sample(topic, t, decoded);
        if (nav && t >= next_track) {
          r.track.push_back({t, decoded.value("x_m", 0.0), decoded.value("y_m", 0.0), decoded.value("depth_m", 0.0)});
          next_track = t + 1.0;
        }
      }));
    } catch (const std::exception& e) {
      if (r.error.empty()) r.error = "its recording: " + std::string(e.what());
    }
  } else if (r.error.empty()) {
    r.error = "no recording (" + file.string() + ")";
  }
  r.scenario_s = last_t;
  r.outcomes = judge.judge(last_t);
  return r;
}

std::string duration(double s) {
  const long t = std::lround(s);
  std::ostringstream o;
  o << t / 60 << ':' << std::setw(2) << std::setfill('0') << t % 60;
  return o.str();
}

}  // namespace

Action add_batch(CLI::App& app) {
  struct Options {
    std::string campaign;
    int jobs = 0;
    std::string out;
    long long runs = -1;
    std::vector<long long> only;
    std::string record = "none";
    std::string merge;
    int domain = 150;
    std::string slice;                 // "I/S": the runs K with K mod S = I
    bool slurm = false;
    bool check = false;
    int slices = 0;
    std::vector<std::string> sbatch;   // after --
  };
  auto o = std::make_shared<Options>();
  app.add_option("campaign", o->campaign, "campaign file (scenarios/campaigns/*.yaml)")->check(CLI::ExistingFile);
  app.add_option("--jobs,-j", o->jobs, "runs at a time (default: the cores)")->check(CLI::Range(1, 64));
  app.add_option("--out,-o", o->out, "output directory (default: out/campaigns/NAME)");
  app.add_option("--runs", o->runs, "only the first N runs of the campaign")->check(CLI::PositiveNumber);
  app.add_option("--only", o->only, "only run K (0-based; repeatable): exactly as inside the campaign")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record", o->record, "keep each run's recording of every topic (run.mcap): none (default: only what the criteria read, judged and deleted), failed, all")
      ->check(CLI::IsMember({"none", "failed", "all"}));
  app.add_option("--merge", o->merge, "make the summary of DIR from its runs' results (an interrupted campaign, a "
                                      "cluster's slices) and exit");
  app.add_option("--domain", o->domain, "first DDS domain id of the runs: job slot j runs on DOMAIN + j (default 150)")
      ->check(CLI::Range(0, 232));
  app.add_option("--slice", o->slice, "only the runs K with K mod S = I (I/S: a cluster's array task); writes no summary")
      ->check([](const std::string& v) -> std::string {
        unsigned i = 0, n = 0;
        char rest = 0;
        if (std::sscanf(v.c_str(), "%u/%u%c", &i, &n, &rest) == 2 && n > 0 && i < n) return "";
        return "--slice '" + v + "' is not I/S with 0 <= I < S";
      });
  app.add_flag("--check", o->check, "check the campaign and every run's scenario as drawn, run nothing (exit 0 or 2)");
  app.add_flag("--slurm", o->slurm, "submit the campaign to Slurm as a job array of --slices tasks and a merge job "
                                    "that depends on it (the output directory must be shared by the nodes)");
  app.add_option("--slices", o->slices, "with --slurm: array tasks (default: one per 10 runs, at most 100)")
      ->check(CLI::Range(1, 10000));
  app.add_option("sbatch", o->sbatch, "with --slurm, after --: options for sbatch (--partition, --time, ...)");
  app.footer("Exit 0 when every run passed every criterion, 1 when any failed (or the campaign was\n"
             "stopped), 2 on bad input. The summary: DIR/summary.csv, summary.json, junit.xml, report.html.\n"
             "  devre batch scenarios/campaigns/exp1_robustness.yaml --jobs 2\n"
             "  devre batch scenarios/campaigns/exp1_robustness.yaml --only 17     # one run, exactly\n"
             "  devre batch scenarios/campaigns/exp1_robustness.yaml --slurm --out /shared/exp1 -- --partition=sim\n"
             "docs/CAMPAIGNS.md");
  return [o] {
    if (o->campaign.empty()) {
      std::cerr << "devre batch: name a campaign file (devre batch --help)\n";
      return 2;
    }
    std::optional<campaign::Campaign> c;
    try {
      c = campaign::Campaign::load(o->campaign, campaign::registry_contract());
    } catch (const ConfigError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    }
    if (!o->merge.empty() && !o->out.empty()) {
      std::cerr << "devre batch: --merge DIR names the directory: give it without --out\n";
      return 2;
    }
    if (o->slurm && (!o->only.empty() || !o->slice.empty() || !o->merge.empty())) {
      std::cerr << "devre batch: --slurm submits the whole campaign (or its first --runs): not with --only, --slice or --merge\n";
      return 2;
    }
    if (!o->sbatch.empty() && !o->slurm) {
      std::cerr << "devre batch: unexpected argument '" << o->sbatch.front() << "' (sbatch options go after --slurm --)\n";
      return 2;
    }
    const fs::path default_out = fs::absolute(fs::path("out/campaigns") / c->name());
    const fs::path out = !o->merge.empty() ? fs::absolute(o->merge) : o->out.empty() ? default_out : fs::absolute(o->out);
    const std::string rerun =
        "devre batch " + o->campaign + (out == default_out ? std::string() : " --out " + out.string()) + " --only";
    auto summarize = [&]() -> int {
      try {
        const auto s = campaign::Summary::collect(out, *c);
        s.write(out, rerun);
        std::cerr << "devre batch: " << s.results.size() << " of " << s.runs << " runs judged, " << s.failed()
                  << " failed; summary in " << (out / "report.html").string() << '\n';
        return s.failed() == 0 ? 0 : 1;
      } catch (const std::exception& e) {
        std::cerr << "devre batch: " << e.what() << '\n';
        return 2;
      }
    };
    if (!o->merge.empty()) {
      const fs::path& dir = out;
      if (!fs::is_directory(dir / "runs")) {
        std::cerr << "devre batch: --merge " << o->merge << ": no runs/ directory (not a campaign's output)\n";
        return 2;
      }
      const auto s = [&] {
        try {
          return std::optional(campaign::Summary::collect(dir, *c));
        } catch (const std::exception& e) {
          std::cerr << "devre batch: " << e.what() << '\n';
          return std::optional<campaign::Summary>();
        }
      }();
      if (!s) return 2;
      s->write(dir, rerun);
      std::cerr << "devre batch: merged " << s->results.size() << " of " << s->runs << " runs, " << s->failed()
                << " failed: " << (dir / "report.html").string() << '\n';
      return s->failed() == 0 && s->results.size() == s->runs ? 0 : 1;
    }
    // Which runs.
    std::vector<std::uint64_t> todo;
    if (!o->only.empty()) {
      for (long long k : o->only) {
        if (static_cast<std::uint64_t>(k) >= c->runs()) {
          std::cerr << "devre batch: --only " << k << ": the campaign has runs 0 to " << c->runs() - 1 << '\n';
          return 2;
        }
        todo.push_back(static_cast<std::uint64_t>(k));
      }
    } else {
      const std::uint64_t n = o->runs > 0 ? std::min<std::uint64_t>(c->runs(), static_cast<std::uint64_t>(o->runs)) : c->runs();
      unsigned slice = 0, slices = 1;
      if (!o->slice.empty()) std::sscanf(o->slice.c_str(), "%u/%u", &slice, &slices);
      for (std::uint64_t k = slice; k < n; k += slices) todo.push_back(k);
    }
    // What each run's recorder keeps: every topic, or what the criteria and the report's tracks read.
    std::string record_topics = ".*";
    if (o->record == "none") {
      std::vector<std::string> read = c->topics();
      if (std::find(read.begin(), read.end(), std::string(topics::kNavState.info.name)) == read.end()) {
        read.emplace_back(topics::kNavState.info.name);
      }
      record_topics = regex_of(read);
    }
    // Every run's scenario checked before the first starts: a bad draw is bad input.
    std::size_t scenario_faults = 0;
    std::map<std::uint64_t, campaign::Run> runs;
    try {
      const ConfigNode root = ConfigNode::load_file(c->scenario());
      if (auto f = root.find("faults"); f && f->is_sequence()) scenario_faults = f->items().size();
      for (std::uint64_t k : todo) {
        campaign::Run run = resolve(*c, k, record_topics);
        check_run(*c, run, scenario_faults);
        runs.emplace(k, std::move(run));
      }
    } catch (const ConfigError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    }
    if (o->check) {
      std::cout << o->campaign << ": campaign " << c->name() << ", " << todo.size() << " runs of "
                << c->scenario().filename().string() << " checked as drawn, " << c->varied().size() << " values varied, "
                << c->faults().size() << (c->faults().size() == 1 ? " fault, " : " faults, ") << c->criteria().size()
                << (c->criteria().size() == 1 ? " criterion\n" : " criteria\n");
      for (const auto& cr : c->criteria()) std::cout << "  " << cr.name << ": " << cr.describe() << '\n';
      return 0;
    }
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
      std::cerr << "devre batch: cannot find this executable (/proc/self/exe)\n";
      return 1;
    }
    const std::string exe(self, static_cast<std::size_t>(n));
    if (o->slurm) {
      const std::uint64_t total = todo.size();
      const int slices = o->slices > 0 ? o->slices : static_cast<int>(std::clamp<std::uint64_t>((total + 9) / 10, 1, 100));
      return submit_slurm(*c, fs::absolute(o->campaign), out, exe, slices, o->runs, o->domain, o->sbatch);
    }
    const int jobs = o->jobs > 0 ? o->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (o->domain + jobs - 1 > 232) {
      std::cerr << "devre batch: --domain " << o->domain << " with " << jobs << " jobs passes domain 232\n";
      return 2;
    }
    fs::create_directories(out / "runs");
    const std::string scenario = fs::absolute(c->scenario()).string();
    std::cerr << "devre batch: " << c->name() << ": " << todo.size() << " runs of " << c->scenario().filename().string()
              << ", " << jobs << " at a time, in " << out.string() << '\n';

    // A worker that died leaves a pipe that a write would take this process down with.
    ::signal(SIGPIPE, SIG_IGN);
    std::vector<Worker> workers(static_cast<std::size_t>(jobs));
    std::size_t next = 0, done = 0, failed = 0;
    const auto start = Clock::now();
    double scenario_total = 0;
    bool stopped = false;
    const bool tty = ::isatty(2) == 1;
    auto progress = [&] {
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(todo.size() - done) : 0;
      const int w = 30;
      const int filled = static_cast<int>(w * static_cast<double>(done) / static_cast<double>(todo.size()));
      std::ostringstream s;
      s << "[" << std::string(filled, '#') << std::string(w - filled, ' ') << "] " << done << "/" << todo.size()
        << " runs, " << done - failed << " passed, " << failed << " failed, " << duration(elapsed) << " elapsed";
      if (done > 0 && done < todo.size()) s << ", ETA " << duration(eta);
      if (elapsed > 0 && scenario_total > 0) s << ", " << std::lround(scenario_total / elapsed) << "x real time";
      if (tty) std::cerr << "\r\033[K" << s.str() << std::flush;
      else std::cerr << s.str() << '\n';
    };
    // Hands the next run to an idle worker (started on its slot's domain if it has none).
    auto dispatch = [&](std::size_t slot) -> bool {
      Worker& w = workers[slot];
      const std::uint64_t k = todo[next];
      const campaign::Run& run = runs.at(k);
      const fs::path dir = out / "runs" / std::to_string(k);
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::ostringstream comment;
      comment << "run " << k << " of campaign " << c->name() << " (" << c->file().string() << "), seed " << run.seed
              << "\nits scenario: " << scenario << " with these values; again, exactly:\n  " << rerun << ' ' << k;
      {
        std::ofstream f(dir / "overrides.yaml");
        f << run.overrides.to_yaml(comment.str());
      }
      const std::vector<std::string> args{exe, "run", scenario, "--serve", "--clock", "lockstep", "--domain",
                                          std::to_string(o->domain + static_cast<int>(slot))};
      const std::string line = dir.string() + "\n";
      auto send = [&] { return ::write(w.to, line.data(), line.size()) == static_cast<ssize_t>(line.size()); };
      if (w.pid < 0 || !send()) {
        end_worker(w);  // none yet, or one that died between runs: a new one takes the run
        if (!start_worker(w, args) || !send()) {
          std::cerr << "devre batch: cannot start a worker: " << std::strerror(errno) << '\n';
          return false;
        }
      }
      w.run = k;
      w.started = Clock::now();
      ++next;
      return true;
    };
    // A run a worker finished (its exit code) or died in (the worker's).
    std::vector<std::tuple<std::uint64_t, int, double>> finished;
    auto busy = [&] {
      return std::count_if(workers.begin(), workers.end(), [](const Worker& w) { return w.run.has_value(); });
    };
    // Every worker ended: told to stop its run first (`interrupt`), else idle and told by its
    // standard input's end.
    auto end_workers = [&](bool interrupt) {
      for (auto& w : workers) {
        if (interrupt && w.pid > 0) ::kill(w.pid, SIGTERM);
      }
      for (auto& w : workers) {
        if (w.pid > 0) end_worker(w);
      }
    };
    for (;;) {
      for (std::size_t slot = 0; !stopped && slot < workers.size() && next < todo.size(); ++slot) {
        if (!workers[slot].run && !dispatch(slot)) {
          end_workers(true);
          return 1;
        }
      }
      // Judged after the idle workers have their next run: judging overlaps running.
      for (const auto& [k, code, wall] : finished) {
        const fs::path dir = out / "runs" / std::to_string(k);
        const auto result = judge(*c, runs.at(k), dir, code, wall);
        scenario_total += result.scenario_s;
        {
          std::ofstream f(dir / "result.json.tmp");
          f << result.to_json().dump(1) << '\n';
        }
        fs::rename(dir / "result.json.tmp", dir / "result.json");
        if (o->record == "none" || (o->record == "failed" && result.passed())) fs::remove(dir / "run.mcap");
        ++done;
        if (!result.passed()) ++failed;
        progress();
      }
      finished.clear();
      if (busy() == 0) break;  // all done, or stopped
      std::vector<pollfd> fds;
      std::vector<std::size_t> of;
      for (std::size_t slot = 0; slot < workers.size(); ++slot) {
        if (!workers[slot].run) continue;
        fds.push_back({workers[slot].from, POLLIN, 0});
        of.push_back(slot);
      }
      const int ready = ::poll(fds.data(), fds.size(), 10);
      if (ready <= 0) {
        if (const int sig = StopSignal::wait_for(std::chrono::milliseconds(0)); sig != 0 && !stopped) {
          stopped = true;
          if (tty) std::cerr << '\n';
          std::cerr << "devre batch: signal " << sig << ": stopping the " << busy()
                    << " runs under way; the finished ones are kept\n";
          end_workers(true);  // an interrupted run is no result
        }
        continue;
      }
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if (fds[i].revents == 0) continue;
        Worker& w = workers[of[i]];
        const std::uint64_t k = *w.run;
        const double wall = std::chrono::duration<double>(Clock::now() - w.started).count();
        // A worker that died in its run is ended: the slot's next run starts a new one.
        if (const auto code = read_answer(w)) finished.emplace_back(k, *code, wall);
      }
    }
    end_workers(false);
    if (tty) std::cerr << '\n';
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    std::cerr << "devre batch: " << done << " runs, " << std::fixed << std::setprecision(1) << scenario_total
              << " s of scenario time in " << elapsed << " s (" << std::setprecision(0) << scenario_total / std::max(elapsed, 1e-9)
              << "x real time)\n";
    if (!o->slice.empty()) {
      // A slice of a cluster's campaign: the merge job makes the summary of them all.
      std::cerr << "devre batch: slice " << o->slice << ": " << done << " runs, " << failed << " failed\n";
      return stopped || failed > 0 ? 1 : 0;
    }
    const int verdict = summarize();
    if (stopped) {
      std::cerr << "devre batch: stopped after " << done << " of " << todo.size() << " runs\n";
      return verdict == 2 ? 2 : 1;
    }
    return verdict;
  };
}

}  // namespace devre::cli
