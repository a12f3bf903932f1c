#include "firmware/firmware_check.h"

#include <nlohmann/json.hpp>

#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <thread>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_folder.h"
#include "firmware/numerics.h"
#include "firmware/record_inputs.h"
#include "firmware/target/wire.h"

#ifndef TRICERT_FIRMWARE_DIR
#define TRICERT_FIRMWARE_DIR ""
#endif
#ifndef TRICERT_QEMU
#define TRICERT_QEMU ""
#endif
#ifndef TRICERT_ARM_SIZE
#define TRICERT_ARM_SIZE ""
#endif
#ifndef TRICERT_ARM_NM
#define TRICERT_ARM_NM ""
#endif

namespace tricert::firmware {

namespace fs = std::filesystem;
using verify::Verdict;

std::vector<FirmwareBuild> DefaultBuilds() {
  const fs::path dir(TRICERT_FIRMWARE_DIR);
  std::vector<FirmwareBuild> b;
  for (const char* opt : {"O2", "Os"}) {
    for (const char* c : {"off", "fast"}) {
      const std::string name = std::string(opt) + "_contract_" + c;
      b.push_back({name, std::string("-") + opt, c, dir.empty() ? fs::path() : dir / ("harness_" + name + ".elf")});
    }
  }
  return b;
}
fs::path FaultElf() {
  const fs::path dir(TRICERT_FIRMWARE_DIR);
  return dir.empty() ? fs::path() : dir / "harness_fault.elf";
}
fs::path DefaultQemu() { return TRICERT_QEMU; }
fs::path DefaultSizeTool() { return TRICERT_ARM_SIZE; }
fs::path DefaultNmTool() { return TRICERT_ARM_NM; }

std::uint64_t UlpDistance(std::uint32_t a, std::uint32_t b) noexcept {
  const auto is_nan = [](std::uint32_t w) { return (w & 0x7F800000u) == 0x7F800000u && (w & 0x007FFFFFu) != 0; };
  if (is_nan(a) || is_nan(b)) return is_nan(a) && is_nan(b) ? 0 : std::numeric_limits<std::uint64_t>::max();
  // Sign-magnitude to a line where consecutive floats are consecutive integers.
  const auto ordered = [](std::uint32_t w) -> std::int64_t {
    const std::int64_t mag = w & 0x7FFFFFFFu;
    return (w & 0x80000000u) != 0 ? -mag : mag;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

int FirmwareCheckExitCode(Verdict v) noexcept {
  switch (v) {
    case Verdict::kPass: return 0;
    case Verdict::kFail: return 1;
    case Verdict::kNotRun: return kExitNotRun;
    case Verdict::kInconclusive: return 3;
  }
  return 3;
}

namespace {

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw IoError(p.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

template <class W>
void AppendWords(const W* w, std::size_t n, std::string* out) {
  out->append(reinterpret_cast<const char*>(w), n * sizeof(W));
}

std::string ParamsBlob(const FlightParams& p) {
  std::string s;
  const std::uint32_t head[2] = {kParamsMagic, LayoutWord()};
  AppendWords(head, 2, &s);
  s.append(reinterpret_cast<const char*>(&p), sizeof p);
  return s;
}

std::array<std::uint32_t, kInputWords> InputWords(const StepInput<float>& in) {
  StepInput<float> copy = in;
  std::array<std::uint32_t, kInputWords> w{};
  int k = 0;
  VisitInput(copy, [&](const char*, float& x) { std::memcpy(&w[static_cast<std::size_t>(k++)], &x, 4); });
  return w;
}
std::array<std::uint32_t, kOutputWords> OutputWords(StepOutput<float> out) {
  std::array<std::uint32_t, kOutputWords> w{};
  int k = 0;
  VisitOutput(out, [&](const char*, float& x) { std::memcpy(&w[static_cast<std::size_t>(k++)], &x, 4); },
              [&](const char*, std::uint32_t& x) { w[static_cast<std::size_t>(k++)] = x; });
  return w;
}
struct OutputName {
  std::string name;
  bool status{false};
};
std::vector<OutputName> OutputNames() {
  StepOutput<float> o{};
  std::vector<OutputName> n;
  VisitOutput(o, [&](const char* s, float&) { n.push_back({s, false}); },
              [&](const char* s, std::uint32_t&) { n.push_back({s, true}); });
  return n;
}

/// Runs a program with a wall-time limit; stdout and stderr to `log`. Returns the exit
/// status (128 + signal when killed by one), or nullopt when it was killed at the limit.
struct ProcessResult {
  int status{-1};
  bool timed_out{false};
  double wall_s{0};
};
ProcessResult RunWithTimeout(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& log,
                             double timeout_s) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw IoError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    if (chdir(cwd.c_str()) != 0) _exit(126);
    execv(args[0], args.data());
    _exit(127);
  }
  ProcessResult r;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.wall_s > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string RunToText(const std::vector<std::string>& argv, const fs::path& tmp, double timeout_s) {
  const fs::path log = tmp / "tool.out";
  const ProcessResult r = RunWithTimeout(argv, tmp, log, timeout_s);
  std::string out = fs::exists(log) ? ReadFile(log) : "";
  fs::remove(log);
  if (r.timed_out || r.status != 0) throw IoError(argv[0] + ": failed (" + out + ")");
  return out;
}

/// arm-none-eabi-size (Berkeley format) of an ELF: text, data, bss.
void MeasureSize(const FirmwareCheckOptions& o, const fs::path& tmp, BuildResult* b) {
  if (o.size_tool.empty()) return;
  std::istringstream in(RunToText({o.size_tool.string(), "-B", b->build.elf.string()}, tmp, 30));
  std::string header;
  std::getline(in, header);
  in >> b->text >> b->data >> b->bss;
  if (o.nm_tool.empty()) return;
  // The step's own footprint: the sizes of the tricert:: symbols (code, constants, data).
  std::istringstream nm(RunToText({o.nm_tool.string(), "-S", "-C", "--size-sort", b->build.elf.string()}, tmp, 30));
  std::string line;
  while (std::getline(nm, line)) {
    std::istringstream l(line);
    std::string addr, size, type;
    l >> addr >> size >> type;
    std::string name;
    std::getline(l, name);
    if (name.find("tricert::controller::") != std::string::npos || name.find("tricert::firmware::FlightStep") != std::string::npos) {
      b->step_code_bytes += std::stoull(size, nullptr, 16);
    }
  }
}

/// The largest -fstack-usage frame of the step's functions (ELF.su, firmware/target).
void MeasureStackUsage(BuildResult* b) {
  const fs::path su = b->build.elf.string() + ".su";
  if (!fs::exists(su)) return;
  std::istringstream in(ReadFile(su));
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string where = line.substr(0, tab);
    // "file:line:col:function": the step's functions are the controller's and FlightStep's
    // float code (the double instantiations are compiled but not linked).
    std::size_t p = std::string::npos, from = 0;
    for (int k = 0; k < 3; ++k) {
      p = where.find(':', from);
      if (p == std::string::npos) break;
      from = p + 1;
    }
    const std::string function = p == std::string::npos ? where : where.substr(p + 1);
    const bool step = where.find("/controller/") != std::string::npos || function.find("FlightStep") != std::string::npos ||
                      function.find("RealStep") != std::string::npos;
    if (!step || function.find("T = double") != std::string::npos) continue;
    const std::uint64_t bytes = std::stoull(line.substr(tab + 1));
    if (bytes > b->stack_su_max) {
      b->stack_su_max = bytes;
      b->stack_su_function = function;
    }
  }
}

struct ControllerInputs {
  std::string name;
  FlightParams params;
  std::vector<StepInput<float>> inputs;
  std::int64_t recorded{0}, envelope{0};
  std::vector<std::array<std::uint32_t, kOutputWords>> host;  ///< the host float32 emulation
  std::string params_blob, inputs_blob;
};

ControllerRun RunOne(const FirmwareCheckOptions& o, const FirmwareBuild& build, const ControllerInputs& c,
                     const fs::path& tmp, const fs::path& out_dir) {
  ControllerRun r;
  r.controller = c.name;
  r.records = static_cast<std::int64_t>(c.inputs.size());
  r.recorded = c.recorded;
  r.envelope = c.envelope;
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  WriteFileFlushed(tmp / "params.bin", c.params_blob);
  WriteFileFlushed(tmp / "inputs.bin", c.inputs_blob);
  std::string args = "harness,arg=params.bin,arg=inputs.bin,arg=outputs.bin,arg=timing.bin,arg=" + std::to_string(o.repeat);
  const std::vector<std::string> argv = {
      o.qemu.string(), "-M", "mps2-an500", "-cpu", "cortex-m7", "-nographic", "-monitor", "none", "-serial", "none",
      "-icount", "shift=0", "-semihosting-config", "enable=on,target=native,arg=" + args,
      "-kernel", fs::absolute(build.elf).string()};
  const ProcessResult p = RunWithTimeout(argv, tmp, tmp / "qemu.log", o.timeout_s);
  r.exit_code = p.status;
  r.timed_out = p.timed_out;
  r.wall_s = p.wall_s;
  const std::string log = fs::exists(tmp / "qemu.log") ? ReadFile(tmp / "qemu.log") : "";
  WriteFileAtomically(out_dir / "qemu.log", log);
  if (p.timed_out) {
    r.failure = "the emulator did not finish in " + std::to_string(o.timeout_s) + " s and was killed";
    return r;
  }
  if (p.status != 0) {
    r.failure = "the harness exited " + std::to_string(p.status) + (log.empty() ? "" : ": " + log.substr(0, 300));
    return r;
  }
  const std::string outputs = fs::exists(tmp / "outputs.bin") ? ReadFile(tmp / "outputs.bin") : "";
  const std::string timing = fs::exists(tmp / "timing.bin") ? ReadFile(tmp / "timing.bin") : "";
  WriteFileAtomically(out_dir / "outputs.bin", outputs);
  WriteFileAtomically(out_dir / "timing.bin", timing);
  const std::size_t n = c.inputs.size();
  if (outputs.size() != n * kOutputWords * 4) {
    r.failure = "outputs.bin holds " + std::to_string(outputs.size()) + " bytes, expected " +
                std::to_string(n * kOutputWords * 4);
    return r;
  }
  TimingHeader h;
  if (timing.size() != sizeof h + n * 4) {
    r.failure = "timing.bin holds " + std::to_string(timing.size()) + " bytes, expected " + std::to_string(sizeof h + n * 4);
    return r;
  }
  std::memcpy(&h, timing.data(), sizeof h);
  if (h.magic != kTimingMagic || h.version != kTimingVersion || h.records != n || h.calibration_ticks == 0 ||
      h.empty_trials == 0) {
    r.failure = "timing.bin: header not as expected (magic, version, record count or calibration)";
    return r;
  }
  // Compare word for word.
  const auto names = OutputNames();
  std::vector<OutputDifference> diff(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    diff[i].output = names[i].name;
    diff[i].status_word = names[i].status;
  }
  std::vector<bool> is_libm(names.size(), false);
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (const auto& [name, ulps] : o.libm_ulps) is_libm[i] = is_libm[i] || names[i].name == name;
  }
  for (std::size_t rec = 0; rec < n; ++rec) {
    bool libm_differs = false, other_differs = false;
    std::uint32_t t[kOutputWords];
    std::memcpy(t, outputs.data() + rec * kOutputWords * 4, sizeof t);
    const auto& hw = c.host[rec];
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (t[i] == hw[i]) continue;
      const std::uint64_t u = names[i].status ? 0 : UlpDistance(hw[i], t[i]);
      if (!names[i].status && u == 0) continue;  // NaNs alike, +0/-0 alike
      (is_libm[i] ? libm_differs : other_differs) = true;
      OutputDifference& d = diff[i];
      ++d.differing;
      if (d.worst_record < 0 || u > d.max_ulps) {
        d.max_ulps = u;
        d.worst_record = static_cast<std::int64_t>(rec);
        d.host_word = hw[i];
        d.target_word = t[i];
      }
    }
    if (other_differs && !libm_differs) {
      if (r.unexplained_records++ == 0) r.first_unexplained = static_cast<std::int64_t>(rec);
    }
  }
  for (auto& d : diff) {
    if (d.differing > 0) r.differences.push_back(d);
  }
  // Instructions per step.
  r.instructions_per_tick = static_cast<double>(h.calibration_instructions) / h.calibration_ticks;
  r.resolution_instructions = r.instructions_per_tick / h.repeat;
  r.overhead_instructions = static_cast<double>(h.empty_ticks_sum) / h.empty_trials * r.instructions_per_tick / h.repeat;
  double sum = 0, mx = 0, mn = std::numeric_limits<double>::infinity();
  for (std::size_t rec = 0; rec < n; ++rec) {
    std::uint32_t ticks = 0;
    std::memcpy(&ticks, timing.data() + sizeof h + rec * 4, 4);
    const double ins = static_cast<double>(ticks) * r.instructions_per_tick / h.repeat - r.overhead_instructions;
    sum += ins;
    mx = std::max(mx, ins);
    mn = std::min(mn, ins);
  }
  r.instructions_mean = n > 0 ? sum / static_cast<double>(n) : 0;
  r.instructions_max = n > 0 ? mx : 0;
  r.instructions_min = n > 0 ? mn : 0;
  r.step_allocations = h.step_allocations;
  r.step_stack_bytes = h.step_stack_bytes;
  r.heap_bytes = h.heap_bytes;
  if (h.step_allocations != 0) r.failure = "the step allocated " + std::to_string(h.step_allocations) + " times";
  return r;
}

Verdict Judge(const FirmwareCheckOptions& o, BuildResult* b) {
  Verdict v = Verdict::kPass;
  for (const ControllerRun& r : b->runs) {
    if (!r.failure.empty()) {
      b->reason += r.controller + ": " + r.failure + "; ";
      v = Verdict::kFail;
      continue;
    }
    if (b->build.contraction != "off") continue;  // reported, not judged
    for (const OutputDifference& d : r.differences) {
      if (d.status_word) {
        b->reason += r.controller + ": status word " + d.output + " differs; ";
        v = Verdict::kFail;
      }
      for (const auto& [name, ulps] : o.libm_ulps) {
        if (d.output == name && d.max_ulps > ulps) {
          b->reason += r.controller + ": " + d.output + " differs by " + std::to_string(d.max_ulps) + " ulps (libm: at most " +
                       std::to_string(ulps) + "); ";
          v = Verdict::kFail;
        }
      }
    }
    if (r.unexplained_records > 0) {
      b->reason += r.controller + ": " + std::to_string(r.unexplained_records) +
                   " records differ where the libm outputs agree (first: record " + std::to_string(r.first_unexplained) + "); ";
      v = Verdict::kFail;
    }
  }
  return v;
}

void ValidateOptions(const FirmwareCheckOptions& o) {
  if (!(o.timeout_s > 0) || !std::isfinite(o.timeout_s)) {
    throw ConfigError("firmware-check timeout = " + std::to_string(o.timeout_s) + ": expected a finite time > 0 [s]");
  }
  if (o.envelope_inputs < 0 || o.envelope_inputs > 100000) {
    throw ConfigError("--envelope = " + std::to_string(o.envelope_inputs) + ": expected an integer in [0, 100000]");
  }
  if (o.repeat < 1 || o.repeat > 4096) {
    throw ConfigError("--repeat = " + std::to_string(o.repeat) + ": expected an integer in [1, 4096]");
  }
  if (o.rate_hz && !(*o.rate_hz > 0 && std::isfinite(*o.rate_hz))) {
    throw ConfigError("--rate = " + std::to_string(*o.rate_hz) + ": expected a finite rate > 0 [Hz]");
  }
}

}  // namespace

FirmwareCheckResult RunFirmwareCheck(const sim::Scenario& s, const FirmwareCheckOptions& o, const fs::path& dir) {
  ValidateOptions(o);
  const auto wall0 = std::chrono::steady_clock::now();
  FirmwareCheckResult result;
  result.scenario = s.name;
  result.cpu_hz = o.cpu_hz;
  result.rate_hz = o.rate_hz.value_or(1.0 / s.integration.sample_period_s);
  result.repeat = o.repeat;
  result.libm_ulps = o.libm_ulps;

  // The inputs and the host float32 emulation, per controller.
  std::vector<ControllerInputs> controllers;
  for (const std::string& name : s.ControllerNames()) {
    ValidateName(name, "controller");
    ControllerInputs c;
    c.name = name;
    c.params = ParamsFor(s, name);
    const std::vector<StepInput<double>> recorded = RecordInputs(s, name);
    std::vector<LabelledInput> labelled;
    for (const auto& in : recorded) labelled.push_back({in, name, InputRegime::kRecorded, -1});
    std::vector<StepInput<double>> envelope;
    for (auto& e : SampleEnvelope(s, labelled, static_cast<std::uint64_t>(o.envelope_inputs), o.envelope_seed)) {
      envelope.push_back(e.input);
    }
    c.recorded = static_cast<std::int64_t>(recorded.size());
    c.envelope = static_cast<std::int64_t>(envelope.size());
    for (const auto& in : recorded) c.inputs.push_back(ConvertInput<float>(in));
    for (const auto& in : envelope) c.inputs.push_back(ConvertInput<float>(in));
    const FlightStep<float> host(c.params);
    for (const auto& in : c.inputs) {
      c.host.push_back(OutputWords(host(in)));
      const auto w = InputWords(in);
      AppendWords(w.data(), w.size(), &c.inputs_blob);
    }
    c.params_blob = ParamsBlob(c.params);
    WriteFileAtomically(PathUnder(dir, fs::path(name) / "params.bin"), c.params_blob);
    WriteFileAtomically(PathUnder(dir, fs::path(name) / "inputs.bin"), c.inputs_blob);
    std::string host_blob;
    for (const auto& w : c.host) AppendWords(w.data(), w.size(), &host_blob);
    WriteFileAtomically(PathUnder(dir, fs::path(name) / "host_outputs.bin"), host_blob);
    controllers.push_back(std::move(c));
  }

  const fs::path tmp = dir / (".qemu." + std::to_string(getpid()));
  const bool have_qemu = !o.qemu.empty() && fs::exists(o.qemu);
  for (const FirmwareBuild& build : o.builds) {
    BuildResult b;
    b.build = build;
    if (!have_qemu) {
      b.reason = o.qemu.empty() ? "qemu-system-arm was not found at configure time"
                                : "qemu-system-arm not found at " + o.qemu.string();
    } else if (build.elf.empty() || !fs::exists(build.elf)) {
      b.reason = build.elf.empty() ? "the firmware was not built (arm-none-eabi-g++ not found at configure time)"
                                   : "the firmware ELF " + build.elf.string() + " does not exist";
    } else {
      fs::create_directories(tmp);
      MeasureSize(o, tmp, &b);
      MeasureStackUsage(&b);
      for (const ControllerInputs& c : controllers) {
        b.runs.push_back(RunOne(o, build, c, tmp, PathUnder(dir, fs::path(c.name) / build.name)));
      }
      b.verdict = Judge(o, &b);
    }
    result.builds.push_back(std::move(b));
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);

  bool any_ran = false;
  Verdict v = Verdict::kPass;
  for (const BuildResult& b : result.builds) {
    if (b.verdict == Verdict::kNotRun) continue;
    any_ran = true;
    v = verify::Worst(v, b.verdict);
  }
  result.verdict = any_ran ? v : Verdict::kNotRun;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  WriteFileAtomically(dir / "firmware_check.json", FirmwareCheckJson(result));
  WriteFileAtomically(dir / "firmware_check.md", FirmwareCheckMarkdown(result));
  return result;
}

namespace {
std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string Hex(std::uint32_t w) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", w);
  return buf;
}
float AsFloat(std::uint32_t w) {
  float f = 0;
  std::memcpy(&f, &w, 4);
  return f;
}
std::string Ulps(std::uint64_t u) {
  return u == std::numeric_limits<std::uint64_t>::max() ? "NaN vs number" : std::to_string(u);
}
}  // namespace

std::string FirmwareCheckMarkdown(const FirmwareCheckResult& r) {
  std::ostringstream m;
  m << "# firmware-check: " << r.scenario << "\n\n";
  m << "Verdict: **" << verify::VerdictName(r.verdict) << "** (wall " << Fmt("%.2f", r.wall_s) << " s)\n\n";
  m << "The Cortex-M7 harness (arm-none-eabi-gcc 12.2, -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard, "
       "newlib-nano) in qemu-system-arm -M mps2-an500, against the host float32 emulation on the same inputs. "
       "NaNs compare equal; status words exactly. With -ffp-contract=off the expected differences are newlib's "
       "libm against glibc's (tanf, atanf, atan2f, asinf: up to 1 ulp at the call, possibly more after the "
       "operations that follow). Allowed:";
  for (const auto& [name, ulps] : r.libm_ulps) m << " " << name << " " << ulps << " ulp";
  m << "; any other output may differ only in a record where one of these does (propagated), else the record is "
       "unexplained and the build fails. The -ffp-contract=fast builds are reported, not judged.\n\n";
  m << "Instructions are QEMU's exact guest instruction count (-icount shift=0, SysTick read in the firmware, "
       "calibrated with a loop of known length, the empty step's overhead subtracted, "
    << r.repeat << " calls per timed record). The CPU share is an **estimate**: it assumes 1 instruction per "
       "cycle at " << Fmt("%.0f", r.cpu_hz / 1e6) << " MHz and a controller rate of " << Fmt("%g", r.rate_hz)
    << " Hz (the Cortex-M7 is dual-issue, but flash wait states, FPU latencies and divisions cost more).\n\n";
  m << "| build | verdict | controller | records | bit-exact | differing outputs (max ulps) | instr/step mean | max "
       "| CPU share (est.) | painted stack [B] |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BuildResult& b : r.builds) {
    if (b.runs.empty()) {
      m << "| " << b.build.name << " | " << verify::VerdictName(b.verdict) << " | | | | not run: " << b.reason
        << " | | | | |\n";
      continue;
    }
    for (const ControllerRun& c : b.runs) {
      std::string diffs;
      for (const auto& d : c.differences) diffs += d.output + " (" + Ulps(d.max_ulps) + ") ";
      if (c.unexplained_records > 0) diffs += "; unexplained records: " + std::to_string(c.unexplained_records);
      if (!c.failure.empty()) diffs = "failed: " + c.failure;
      m << "| " << b.build.name << " | " << verify::VerdictName(b.verdict) << " | " << c.controller << " | "
        << c.records << " | " << (c.bit_exact() ? "yes" : "no") << " | " << (diffs.empty() ? "-" : diffs) << " | "
        << Fmt("%.0f", c.instructions_mean) << " | " << Fmt("%.0f", c.instructions_max) << " | "
        << Fmt("%.3f %%", 100.0 * c.instructions_mean * r.rate_hz / r.cpu_hz) << " (max "
        << Fmt("%.3f %%", 100.0 * c.instructions_max * r.rate_hz / r.cpu_hz) << ") | " << c.step_stack_bytes << " |\n";
    }
  }
  m << "\n| build | flash = text + data [B] | RAM = data + bss [B] | step code (tricert:: symbols) [B] | largest "
       "step frame (.su) [B] |\n|---|---|---|---|---|\n";
  for (const BuildResult& b : r.builds) {
    if (b.runs.empty()) continue;
    m << "| " << b.build.name << " | " << b.text + b.data << " | " << b.data + b.bss << " | " << b.step_code_bytes
      << " | " << b.stack_su_max << " (" << b.stack_su_function << ") |\n";
  }
  m << "\nRAM includes the harness's record buffers (86 KiB of .bss) and newlib's; the heap is newlib-nano's stdio "
       "buffers only (the step's allocations are counted through --wrap=malloc and must be 0). The .su column is "
       "the largest single frame among the step's functions (no call-graph sum); the painted stack is the depth "
       "the deepest call chain of the step actually reached (the stack painted before each batch of records).\n";
  bool any_diff = false;
  for (const BuildResult& b : r.builds) {
    for (const ControllerRun& c : b.runs) {
      for (const auto& d : c.differences) {
        if (!any_diff) {
          m << "\n## Differences\n\n| build | controller | output | records differing | max ulps | worst record "
               "| host | target |\n|---|---|---|---|---|---|---|---|\n";
          any_diff = true;
        }
        m << "| " << b.build.name << " | " << c.controller << " | " << d.output << " | " << d.differing << " | "
          << Ulps(d.max_ulps) << " | " << d.worst_record << " | " << Hex(d.host_word) << " ("
          << Fmt("%.9g", AsFloat(d.host_word)) << ") | " << Hex(d.target_word) << " ("
          << Fmt("%.9g", AsFloat(d.target_word)) << ") |\n";
      }
    }
  }
  for (const BuildResult& b : r.builds) {
    if (!b.reason.empty() && !b.runs.empty()) m << "\n" << b.build.name << ": " << b.reason << "\n";
  }
  return m.str();
}

std::string FirmwareCheckJson(const FirmwareCheckResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["verdict"] = verify::VerdictName(r.verdict);
  j["wall_s"] = r.wall_s;
  j["rate_hz"] = r.rate_hz;
  j["cpu_hz"] = r.cpu_hz;
  j["repeat"] = r.repeat;
  j["libm_ulps"] = nlohmann::json::object();
  for (const auto& [name, ulps] : r.libm_ulps) j["libm_ulps"][name] = ulps;
  j["cpu_share_assumption"] = "estimate: 1 instruction per cycle";
  j["builds"] = nlohmann::json::array();
  for (const BuildResult& b : r.builds) {
    nlohmann::json jb;
    jb["name"] = b.build.name;
    jb["optimisation"] = b.build.optimisation;
    jb["fp_contract"] = b.build.contraction;
    jb["elf"] = b.build.elf.string();
    jb["verdict"] = verify::VerdictName(b.verdict);
    jb["reason"] = b.reason;
    jb["size"] = {{"text", b.text}, {"data", b.data}, {"bss", b.bss}, {"flash", b.text + b.data},
                  {"ram", b.data + b.bss}, {"step_code_bytes", b.step_code_bytes}};
    jb["stack_su"] = {{"max_frame_bytes", b.stack_su_max}, {"function", b.stack_su_function},
                      {"method", "largest single frame of the step's functions (-fstack-usage), no call-graph sum"}};
    jb["runs"] = nlohmann::json::array();
    for (const ControllerRun& c : b.runs) {
      nlohmann::json jc;
      jc["controller"] = c.controller;
      jc["records"] = c.records;
      jc["recorded"] = c.recorded;
      jc["envelope"] = c.envelope;
      jc["exit_code"] = c.exit_code;
      jc["timed_out"] = c.timed_out;
      jc["failure"] = c.failure;
      jc["wall_s"] = c.wall_s;
      jc["bit_exact"] = c.bit_exact();
      jc["unexplained_records"] = c.unexplained_records;
      jc["first_unexplained_record"] = c.first_unexplained;
      jc["instructions"] = {{"mean", c.instructions_mean}, {"max", c.instructions_max}, {"min", c.instructions_min},
                            {"per_tick", c.instructions_per_tick}, {"resolution", c.resolution_instructions},
                            {"overhead_subtracted", c.overhead_instructions}};
      jc["cpu_share_estimate"] = {{"mean", c.instructions_mean * r.rate_hz / r.cpu_hz},
                                  {"max", c.instructions_max * r.rate_hz / r.cpu_hz}};
      jc["step_allocations"] = c.step_allocations;
      jc["step_stack_bytes_painted"] = c.step_stack_bytes;
      jc["heap_bytes"] = c.heap_bytes;
      jc["differences"] = nlohmann::json::array();
      for (const auto& d : c.differences) {
        jc["differences"].push_back({{"output", d.output}, {"status_word", d.status_word}, {"differing", d.differing},
                                     {"max_ulps", d.max_ulps}, {"worst_record", d.worst_record},
                                     {"host_word", Hex(d.host_word)}, {"target_word", Hex(d.target_word)}});
      }
      jb["runs"].push_back(jc);
    }
    j["builds"].push_back(jb);
  }
  return j.dump(2) + "\n";
}

}  // namespace tricert::firmware
