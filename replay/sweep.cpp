#include "sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "checkpoint.hpp"
#include "config.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "run_dir.hpp"
#include "verify.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

constexpr char kSep = '\x1f';  // between the overrides of one member in members.tsv

std::string members_tsv(const SweepFile& s) {
  std::ostringstream out;
  out << "# shearcell sweep members: name, kind, config, overrides, base, at_s, until_s, "
         "branch_set (tab-separated; overrides separated by 0x1f)\n";
  char buf[64];
  for (const SweepMember& m : s.members) {
    std::string sets;
    for (const std::string& x : m.sets) sets += (sets.empty() ? "" : std::string(1, kSep)) + x;
    out << m.name << '\t' << (m.base.empty() ? "run" : "branch") << '\t' << m.config << '\t' << sets
        << '\t' << m.base << '\t';
    std::snprintf(buf, sizeof buf, "%.17g\t%.17g", m.branch_at_s, m.branch_until_s);
    out << buf << '\t' << m.branch_set << "\n";
  }
  return out.str();
}

volatile sig_atomic_t g_stop = 0;
extern "C" void on_sweep_signal(int) {
  g_stop = 1;
}

// SIGINT and SIGTERM set g_stop while it lives (then the old handlers come back).
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    g_stop = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// Waits for child `which` (-1: any child) and returns its pid, or -1 on an error other than
// a signal. Once SIGINT or SIGTERM has reached this process, every pid of `running` gets
// SIGTERM, once, so it checkpoints and stops. It polls rather than blocks: a signal that
// lands just before a blocking waitpid would otherwise be forwarded only when some member
// happened to end by itself.
pid_t wait_forwarding_stop(pid_t which, const std::vector<pid_t>& running, int& status,
                           bool& forwarded) {
  for (;;) {
    if (g_stop && !forwarded) {
      for (const pid_t p : running) kill(p, SIGTERM);
      forwarded = true;
    }
    const pid_t pid = waitpid(which, &status, WNOHANG);
    if (pid > 0) return pid;
    if (pid < 0 && errno != EINTR) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<std::string> member_command(const std::string& dir, const SweepMember& m,
                                        const MemberStatus& st, int threads,
                                        const std::string& binary) {
  const std::string run = (fs::path(dir) / m.name).string();
  std::vector<std::string> a = {binary};
  const std::string t = std::to_string(threads);
  if (st.state == "stopped" || st.state == "interrupted" ||
      (st.state == "unstable" || st.state == "failed")) {
    if (fs::exists(fs::path(run) / "events.jsonl")) {
      a.insert(a.end(), {"resume", run, "--threads", t});
      return a;
    }
    fs::remove_all(run);  // failed before its first event: start again
  }
  if (m.base.empty()) {
    a.insert(a.end(), {"run", m.config, "--out", run, "--threads", t});
    for (const std::string& s : m.sets) a.insert(a.end(), {"--set", s});
  } else {
    char at[64], until[64];
    std::snprintf(at, sizeof at, "%.17g", m.branch_at_s);
    std::snprintf(until, sizeof until, "%.17g", m.branch_until_s);
    a.insert(a.end(), {"branch", (fs::path(dir) / m.base).string(), "--at", at, "--out", run,
                       "--until", until, "--set", m.branch_set, "--threads", t});
  }
  return a;
}

// Start a member process with its output appended to `log`. It gets SIGTERM when the
// sweep dies (even by SIGKILL), so it checkpoints and stops instead of running on alone.
pid_t spawn_logged(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& s : copy) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw InputError(args[0] + ": cannot start a member process");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The last lines of a member's log: what a failure said.
std::string tail_of(const std::string& path) {
  std::istringstream in(read_text_file(path));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string out;
  for (std::size_t k = lines.size() > 3 ? lines.size() - 3 : 0; k < lines.size(); ++k)
    out += lines[k] + "\n";
  return out;
}

}  // namespace

void default_jobs(int cores, int& jobs, int& threads, std::string& why) {
  if (threads <= 0) threads = 1;
  if (jobs <= 0) jobs = std::max(1, cores / threads);
  why = std::to_string(jobs) + " jobs x " + std::to_string(threads) + " thread(s) on " +
        std::to_string(cores) +
        " cores: independent 1-thread runs side by side do more steps per second here than one "
        "multi-thread run (replay of a nu0804 run: 2 x 1 thread 34.3 s, 1 x 2 threads 50.9 s)";
}

void prepare_sweep_dir(const SweepFile& sweep, const std::string& dir) {
  const std::string tsv = members_tsv(sweep);
  const fs::path file = fs::path(dir) / "members.tsv";
  if (fs::exists(file)) {
    if (read_text_file(file.string()) != tsv)
      throw InputError(dir + ": holds a different sweep (members.tsv differs); use a new --out");
  } else {
    if (fs::exists(dir) && !fs::is_empty(dir))
      throw InputError(dir + ": --out is not empty and is not a sweep directory");
    fs::create_directories(fs::path(dir) / "logs");
    write_file_atomic(file.string(), tsv);
    std::ofstream(fs::path(dir) / "sweep.toml") << read_text_file(sweep.path);
  }
  fs::create_directories(fs::path(dir) / "logs");
  char every[64];
  std::snprintf(every, sizeof every, "%.17g", sweep.window_every_s);
  write_file_atomic((fs::path(dir) / "analysis.txt").string(),
                    "window = " + sweep.window + "\nevery = " + every + "\n");
}

std::vector<SweepMember> read_members(const std::string& dir) {
  const fs::path file = fs::path(dir) / "members.tsv";
  if (!fs::exists(file)) throw InputError(dir + ": not a sweep directory (no members.tsv)");
  std::istringstream in(read_text_file(file.string()));
  std::string line;
  std::vector<SweepMember> out;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t b = 0;
    for (std::size_t e; (e = line.find('\t', b)) != std::string::npos; b = e + 1)
      f.push_back(line.substr(b, e - b));
    f.push_back(line.substr(b));
    if (f.size() != 8) throw InputError(file.string() + ": malformed line: " + line);
    SweepMember m;
    m.name = f[0];
    m.config = f[2];
    for (std::size_t s = 0, e; !f[3].empty(); s = e + 1) {
      e = f[3].find(kSep, s);
      m.sets.push_back(f[3].substr(s, e == std::string::npos ? std::string::npos : e - s));
      if (e == std::string::npos) break;
    }
    m.base = f[4];
    m.branch_at_s = std::stod(f[5]);
    m.branch_until_s = std::stod(f[6]);
    m.branch_set = f[7];
    out.push_back(std::move(m));
  }
  return out;
}

MemberStatus member_status(const std::string& dir, const SweepMember& m) {
  MemberStatus st;
  st.name = m.name;
  const fs::path run = fs::path(dir) / m.name;
  const fs::path failed = fs::path(dir) / "logs" / (m.name + ".failed");
  if (fs::exists(failed)) {
    st.state = "failed";
    st.failure = read_text_file(failed.string());
  }
  if (!fs::exists(run / "events.jsonl")) {
    if (st.state.empty()) st.state = "pending";
    return st;
  }
  const LogCheck log = check_event_log(read_text_file((run / "events.jsonl").string()));
  if (log.events.empty()) {
    if (st.state.empty()) st.state = "pending";
    return st;
  }
  const EventLine& last = log.events.back();
  st.time_s = last.time_s;
  st.last_event = last.type;
  st.state_hash = last.state_hash;
  std::vector<std::string> walls, types;
  for (const EventLine& e : log.events) walls.push_back(e.wall_time), types.push_back(e.type);
  st.wall_s = original_wall_s(walls, types);
  try {
    const Config c = load_config((run / "config.toml").string());
    if (c.scene == Scene::couette)
      st.rotations = c.protocol.shear_omega_rad_s *
                     std::max(0.0, last.time_s - c.protocol.compress_duration_s) / (2 * M_PI);
  } catch (const InputError&) {
  }
  bool locked = false;
  try {
    RunDirLock probe(run.string());
  } catch (const InputError&) {
    locked = true;
  }
  if (locked)
    st.state = "running";
  else if (last.type == "run_finished")
    st.state = "finished";
  else if (last.type == "instability_detected")
    st.state = "unstable";
  else if (st.state != "failed")
    st.state = last.type == "stopped" ? "stopped" : "interrupted";
  return st;
}

int run_member(const std::string& dir, std::size_t index, int threads, const std::string& binary) {
  const std::vector<SweepMember> members = read_members(dir);
  if (index >= members.size())
    throw InputError(dir + ": member " + std::to_string(index) + " does not exist (" +
                     std::to_string(members.size()) + " members)");
  const SweepMember& m = members[index];
  const MemberStatus st = member_status(dir, m);
  if (st.state == "finished") return 0;
  if (!m.base.empty() &&
      member_status(
          dir, *std::find_if(members.begin(), members.end(), [&](const SweepMember& x) {
            return x.name == m.base;
          })).state != "finished")
    throw InputError(m.name + ": its base run " + m.base + " has not finished");
  const std::string log = (fs::path(dir) / "logs" / (m.name + ".log")).string();
  // SIGINT/SIGTERM (a scheduler's warning) go on to the member, which checkpoints; this
  // process returns only when the member has stopped and released its directory.
  const StopSignals guard;
  const pid_t pid = spawn_logged(member_command(dir, m, st, threads, binary), log);
  int status = 0;
  bool forwarded = false;
  wait_forwarding_stop(pid, {pid}, status, forwarded);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

namespace {

// A local sweep: up to `jobs` members at a time, each started once its base has finished,
// and each one's end recorded as it comes.
class LocalSweep {
 public:
  LocalSweep(const SweepOptions& opt, int jobs, int threads)
      : opt_(opt), dir_(opt.out_dir), members_(read_members(dir_)), jobs_(jobs), threads_(threads) {
    for (const SweepMember& m : members_) {
      const MemberStatus st = member_status(dir_, m);
      if (st.state == "failed" && opt.retry_failed)
        fs::remove(fs::path(dir_) / "logs" / (m.name + ".failed"));
      state_[m.name] = st.state;
    }
  }

  std::size_t size() const { return members_.size(); }

  int run() {
    for (;;) {
      start_ready();
      if (running_.empty()) break;
      int status = 0;
      std::vector<pid_t> pids;
      for (const auto& [p, k] : running_) pids.push_back(p);
      const pid_t pid = wait_forwarding_stop(-1, pids, status, forwarded_);
      if (pid < 0) break;
      ended(pid, status);
    }
    if (g_stop) return 130;
    for (const auto& [name, s] : state_) any_failed_ = any_failed_ || s == "failed";
    return any_failed_ ? 1 : 0;
  }

 private:
  std::string log_of(const SweepMember& m) const {
    return (fs::path(dir_) / "logs" / (m.name + ".log")).string();
  }

  // Starts every member that is ready, while there is room and no stop signal came.
  void start_ready() {
    for (std::size_t k = 0;
         k < members_.size() && !g_stop && static_cast<int>(running_.size()) < jobs_; ++k) {
      const SweepMember& m = members_[k];
      std::string& s = state_[m.name];
      // A failed member runs again once per sweep with --retry-failed (its config may have
      // been mended); an unstable one never: resumed, it would meet the same instability, bit
      // for bit (and a retry that ends as it began must not start it again and again).
      const bool retry = s == "failed" && opt_.retry_failed && !retried_.count(m.name);
      const bool todo = s == "pending" || s == "stopped" || s == "interrupted" || retry;
      if (!todo) continue;
      if (retry) retried_.insert(m.name);
      if (!m.base.empty() && state_[m.base] != "finished") continue;
      const MemberStatus st = member_status(dir_, m);
      running_[spawn_logged(member_command(dir_, m, st, threads_, opt_.binary), log_of(m))] = k;
      if (opt_.progress) *opt_.progress << "sweep: started " << m.name << " (" << s << ")\n";
      s = "running";
    }
  }

  // Member process `pid` ended with `status`: failed (bad input, or an error that is not an
  // instability or a signal; the reason in logs/NAME.failed), or as its log says.
  void ended(pid_t pid, int status) {
    const auto it = running_.find(pid);
    if (it == running_.end()) return;
    const SweepMember& m = members_[it->second];
    running_.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const MemberStatus st = member_status(dir_, m);
    std::string& s = state_[m.name];
    if (code == 2 || (code != 0 && code != 3 && !WIFSIGNALED(status))) {
      s = "failed";
      any_failed_ = true;
      std::ofstream(fs::path(dir_) / "logs" / (m.name + ".failed"))
          << "exit status " << code << ": " << tail_of(log_of(m));
    } else {
      s = st.state;
    }
    if (opt_.progress)
      *opt_.progress << "sweep: " << m.name << " " << s << " (exit " << code << ")\n";
  }

  const SweepOptions& opt_;
  const std::string& dir_;
  const std::vector<SweepMember> members_;
  const int jobs_, threads_;
  std::map<std::string, std::string> state_;  // name -> state at the start or as it ended
  std::map<pid_t, std::size_t> running_;
  std::set<std::string> retried_;
  bool any_failed_ = false;
  bool forwarded_ = false;  // SIGTERM sent to the members running when a stop signal came
};

}  // namespace

int run_sweep(const SweepFile& sweep, const SweepOptions& opt) {
  prepare_sweep_dir(sweep, opt.out_dir);
  int threads = opt.threads_per_job > 0 ? opt.threads_per_job : sweep.threads_per_job;
  int jobs = opt.jobs;
  std::string why;
  default_jobs(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), jobs, threads,
               why);
  const StopSignals guard;
  LocalSweep local(opt, jobs, threads);
  if (opt.progress) *opt.progress << "sweep: " << local.size() << " members; " << why << "\n";
  return local.run();
}

}  // namespace shearcell
