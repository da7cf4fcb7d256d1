// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// fuzz_seeds SOURCE_DIR OUT_DIR: writes the fuzz harnesses' seed corpora,
// made from the files the repository ships (so they follow the files), into
// OUT_DIR/<harness>/ (emptied first):
//   scenario      every scenario file (scenarios/*.yaml, tests' scenario
//                 files) and every ```yaml block of the documentation
//   expr          every `metric:` and `expr:` string in those
//   vehicle       scenarios/vehicles/*.yaml
//   serial_frame  the device lines the firmware sends (centre, extremes, a
//                 frame split across reads) and the host's feedback frames
//                 as format_feedback_frame writes them
//   dds_sample    the dds_joystick default limits and samples as
//                 omniexec-joystick writes them (centred, deflected, a
//                 second writer, a restart)
// and the dictionaries OUT_DIR/scenario.dict and vehicle.dict.
// Hand-written seeds live in tests/fuzz/corpus/<harness>/ and regression
// inputs in tests/fuzz/regressions/<harness>/; the runner (tests/fuzz/run)
// passes all three.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#if defined(OMNIEXEC_FUZZ_SERIAL)  // the serial_joystick plugin is built
#include "frame_parser.hpp"
#endif
#include "omniexec_signals.h"

namespace fs = std::filesystem;

namespace {

struct Out {
  fs::path dir;
  std::set<std::string> seen;  // one file per distinct content
  int n = 0;
  void add(const std::string& name, const std::string& bytes) {
    if (!seen.insert(bytes).second) return;
    std::string clean = name;
    for (char& c : clean) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
    }
    std::ofstream f(dir / clean, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) {
      std::fprintf(stderr, "fuzz_seeds: cannot write %s\n", (dir / clean).c_str());
      std::exit(1);
    }
    ++n;
  }
};

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<fs::path> files(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The ```yaml blocks of a Markdown file.
std::vector<std::string> yaml_blocks(const std::string& md) {
  std::vector<std::string> out;
  std::istringstream in(md);
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line.rfind("```yaml", 0) == 0) {
      inside = true;
      block.clear();
    } else if (inside && line.rfind("```", 0) == 0) {
      inside = false;
      out.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return out;
}

// Every scalar under a key "metric" or "expr", anywhere.
void expressions(const YAML::Node& n, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if ((key == "metric" || key == "expr") && kv.second.IsScalar()) out.push_back(kv.second.Scalar());
      expressions(kv.second, out);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) expressions(e, out);
  }
}

void scenario_and_expr(const fs::path& src, Out& scen, Out& expr) {
  std::vector<std::pair<std::string, std::string>> texts;  // name, text
  for (const auto& p : files(src / "scenarios", ".yaml")) texts.emplace_back(p.filename().string(), read(p));
  for (const auto& p : {src / "tests/servo_id_steps.yaml", src / "tests/out_of_tree/lowpass/scenario.yaml"}) {
    if (fs::exists(p)) texts.emplace_back("tests_" + p.filename().string(), read(p));
  }
  std::vector<fs::path> docs = files(src / "docs", ".md");
  for (const char* d : {"core/dds/README.md"}) docs.push_back(src / d);
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(src / "plugins", ec)) {
    if (e.is_regular_file() && e.path().filename() == "README.md") docs.push_back(e.path());
  }
  std::sort(docs.begin(), docs.end());
  const std::string base_text = read(src / "scenarios/hover_step.yaml");
  for (const auto& d : docs) {
    const std::vector<std::string> blocks = yaml_blocks(read(d));
    const std::string base = fs::relative(d, src).string();
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const std::string name = base + "_" + std::to_string(i) + ".yaml";
      texts.emplace_back(name, blocks[i]);
      // A fragment (a few keys of a scenario) also completed into a whole
      // scenario: scenarios/hover_step.yaml with the fragment's keys in
      // place of its own, so that it gets past the first checks.
      try {
        const YAML::Node frag = YAML::Load(blocks[i]);
        if (!frag.IsMap() || frag["name"]) continue;
        YAML::Node whole = YAML::Load(base_text);
        for (const auto& kv : frag) whole[kv.first.Scalar()] = kv.second;
        YAML::Emitter e;
        e << whole;
        texts.emplace_back("whole_" + name, std::string(e.c_str()) + "\n");
      } catch (const YAML::Exception&) {
      }
    }
  }
  // The shipped scenarios once more with --set overrides (the harness takes
  // "#set key=value" lines as --set).
  for (const auto& p : files(src / "scenarios", ".yaml")) {
    texts.emplace_back("set_" + p.filename().string(),
                       "#set duration=2\n#set seed=7\n#set record.rate=100\n#set tasks.x=pid\n" + read(p));
  }
  // ... and with the DDS bridge on (the dds: section's checks), where they
  // have no dds: section.
  for (const auto& p : files(src / "scenarios", ".yaml")) {
    const std::string text = read(p);
    if (text.find("\ndds:") != std::string::npos) continue;
    texts.emplace_back("dds_" + p.filename().string(),
                       text + "\ndds:\n  enabled: true\n  ros2: {enabled: true, clock: true, prefix: /uav1}\n"
                              "  topics:\n    state: {signal: state, rate: 100}\n    timing: {signal: timing}\n");
  }
  int k = 0;
  for (const auto& [name, text] : texts) {
    scen.add(name, text);
    std::vector<std::string> ex;
    try {
      expressions(YAML::Load(text), ex);
    } catch (const YAML::Exception&) {
      continue;  // a fragment that is no YAML document on its own
    }
    for (const auto& e : ex) expr.add("expr_" + std::to_string(k++), e);
  }
}

void vehicle(const fs::path& src, Out& out) {
  for (const auto& p : files(src / "scenarios/vehicles", ".yaml")) out.add(p.filename().string(), read(p));
}

void serial_frame([[maybe_unused]] Out& out) {
#if defined(OMNIEXEC_FUZZ_SERIAL)
  namespace sj = omniexec::serial_joystick;
  // First byte: how many bytes each read takes (1 + b % 64).
  const std::string centre = "ia1000b1000c1000d1000p1000r1000o\r\n";
  out.add("centre", std::string(1, '\x3f') + centre);
  out.add("centre_bytewise", std::string(1, '\0') + centre + centre);
  out.add("extremes", std::string(1, '\x07') + "ia0b2000c0d2000p0r2000o\r\nia2000b0c2000d0p2000r0o\r\n");
  out.add("split", std::string(1, '\x10') + "ia1000b1000c10" + "00d1000p1000r1000o\r\nia9" + "99b1001c1002d1003p998r997o\r\n");
  char buf[sj::kFeedbackFrameMax];
  for (const auto& counts : {std::array<int, 4>{1000, 1000, 1000, 1000}, std::array<int, 4>{0, 2000, 1, 1999}}) {
    const std::size_t n = sj::format_feedback_frame(counts, buf);
    out.add("feedback_" + std::to_string(counts[1]), std::string(1, '\x3f') + std::string(buf, n));
  }
#endif
}

void dds_sample(Out& out) {
  // Header: stick, body, rate limits as fractions of their ranges (the
  // defaults: 1000 counts at 2 pi / 4096 of pi; pi / 2 of pi; 100 of 1e4),
  // max_age (word % 4 == 0: off), CLOCK_REALTIME.
  auto frac = [](double f) { return static_cast<std::uint64_t>(f * 0x1.0p53) << 11; };
  std::string h;
  auto put = [&h](const void* p, std::size_t n) { h.append(static_cast<const char*>(p), n); };
  for (std::uint64_t w : {frac(1000.0 * 2.0 / 4096.0), frac(0.5), frac(100.0 / 1e4), std::uint64_t{0},
                          std::uint64_t{1767225600000000000ull} << 1}) {
    put(&w, 8);
  }
  const std::string header = h;
  std::string samples;
  std::uint64_t seq = 0;
  auto sample = [&](double lx, double ry, double roll, double valid, unsigned char writer) {
    omniexec_dds_Sticks s{};
    s.tick = static_cast<long long>(++seq);
    s.t = 0.01 * static_cast<double>(seq);
    s.left[0] = lx;
    s.right[1] = ry;
    s.body[0] = roll;
    s.rate[0] = 0.5;
    s.valid = valid;
    s.seq = seq;
    s.stamp_ns = 1767225600000000000ll + static_cast<long long>(seq) * 10000000ll;
    samples.append(reinterpret_cast<const char*>(&s), sizeof s);
    samples.push_back(static_cast<char>(writer));
  };
  sample(0, 0, 0, 1, 0);
  out.add("centred", header + samples);
  sample(0.5, -0.5, 0.1, 1, 0);
  sample(0.5, -0.5, 0.1, 0, 0);
  out.add("deflected", header + samples);
  seq = 0;
  sample(0.1, 0.1, 0, 1, 1);  // a restarted joystick: a new writer from seq 1
  out.add("restart", header + samples);
  // With max_age = 0.1 s.
  std::string aged = header;
  const std::uint64_t age = (frac(0.1 / 3600.0)) | 1;
  std::memcpy(aged.data() + 24, &age, 8);
  out.add("max_age", aged + samples);
}

// libFuzzer dictionaries (-dict) of the YAML harnesses: the YAML tokens of
// tests/fuzz/dict/yaml.dict, and for the scenario the plugin names (the
// loader looks for a file: no comparison tells the fuzzer the names).
void dictionaries(const fs::path& src, const fs::path& dst) {
  const std::string yaml = read(src / "tests/fuzz/dict/yaml.dict");
  std::string plugins;
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& category : fs::directory_iterator(src / "plugins", ec)) {
    if (!category.is_directory() || category.path().filename() == "common") continue;
    for (const auto& p : fs::directory_iterator(category.path(), ec)) {
      if (p.is_directory()) names.push_back(p.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  for (const auto& n : names) plugins += "\"" + n + "\"\n";
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream f(dst / name, std::ios::binary);
    f << text;
  };
  write("scenario.dict", yaml + "# plugin names\n" + plugins);
  write("vehicle.dict", yaml);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seeds SOURCE_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path src = argv[1];
  const fs::path dst = argv[2];
  std::vector<Out> outs;
  for (const char* h : {"scenario", "expr", "vehicle", "serial_frame", "dds_sample"}) {
    Out o;
    o.dir = dst / h;
    fs::remove_all(o.dir);
    fs::create_directories(o.dir);
    outs.push_back(std::move(o));
  }
  scenario_and_expr(src, outs[0], outs[1]);
  vehicle(src, outs[2]);
  serial_frame(outs[3]);
  dds_sample(outs[4]);
  dictionaries(src, dst);
  for (const Out& o : outs) std::printf("fuzz_seeds: %d in %s\n", o.n, o.dir.c_str());
  return 0;
}
