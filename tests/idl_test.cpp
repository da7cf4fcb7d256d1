// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The DDS types (core/dds/omniexec_signals.idl) are kept by hand beside the
// signal definitions (core/include/omniexec/signals.hpp, the source of
// truth): this test reads the IDL and checks every struct that mirrors a
// signal type field for field (after `tick` and `t`: the same names, in the
// same order, each `double` with the same element count), that each field's
// comment states its unit, and that every signal type the DDS bridge can
// publish has its struct. It needs no DDS: it is a check of the text.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "omniexec/signals.hpp"

namespace omniexec {
namespace {

struct IdlField {
  std::string type, name, comment;
  int count = 1;
};

// struct name -> fields, from the text of an IDL file; array sizes may
// name the file's `const long` constants.
std::map<std::string, std::vector<IdlField>> parse_idl(const std::string& text) {
  std::map<std::string, int> constants;
  std::map<std::string, std::vector<IdlField>> out;
  const std::regex constant(R"(^\s*const\s+long\s+(\w+)\s*=\s*(\d+)\s*;)");
  const std::regex open(R"(^\s*(?:@\w+\s+)*struct\s+(\w+)\s*\{)");
  const std::regex field(R"(^\s*((?:unsigned\s+)?(?:long\s+long|long|double))\s+(\w+)(?:\[(\w+)\])?\s*;\s*(?://\s*(.*))?$)");
  std::istringstream in(text);
  std::string line, current;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, constant)) {
      constants[m[1]] = std::stoi(m[2]);
    } else if (std::regex_search(line, m, open)) {
      current = m[1];
      out[current];
    } else if (!current.empty() && std::regex_search(line, m, field)) {
      IdlField f{m[1], m[2], m[4], 1};
      if (m[3].matched) {
        const std::string n = m[3];
        f.count = std::isdigit(static_cast<unsigned char>(n[0])) ? std::stoi(n) : constants.at(n);
      }
      out[current].push_back(f);
    } else if (line.find("};") != std::string::npos) {
      current.clear();
    }
  }
  return out;
}

const std::map<std::string, std::vector<IdlField>>& idl() {
  static const auto structs = [] {
    std::ifstream in(std::string(OMNIEXEC_SOURCE_DIR) + "/core/dds/omniexec_signals.idl");
    std::stringstream s;
    s << in.rdbuf();
    return parse_idl(s.str());
  }();
  return structs;
}

// Signal types the bridge cannot publish (core/dds/dds_bridge.cpp,
// descriptor_of), so they have no DDS type: a dimensionless scalar.
bool unpublished(SignalType t) { return t == SignalType::Scalar; }

TEST(Idl, TheParserSeesTheFile) {
  ASSERT_GE(idl().size(), 9u);
  ASSERT_TRUE(idl().count("RunEvent"));
  EXPECT_EQ(idl().at("ActuatorCommand").at(2).count, kMaxActuators);  // a named constant
}

TEST(Idl, EveryPublishedSignalTypeHasAStructThatMirrorsItFieldForField) {
  for (const auto& type : all_signal_types()) {
    const auto it = idl().find(type.cpp_name);
    if (unpublished(type.type)) {
      EXPECT_EQ(it, idl().end()) << type.cpp_name << " is listed as unpublished but has a DDS struct";
      continue;
    }
    ASSERT_NE(it, idl().end()) << "no @final struct " << type.cpp_name << " in omniexec_signals.idl";
    const auto& fields = it->second;
    ASSERT_GE(fields.size(), 2u + type.fields.size()) << type.cpp_name;
    EXPECT_EQ(fields[0].name, "tick") << type.cpp_name;
    EXPECT_EQ(fields[0].type, "long long") << type.cpp_name;
    EXPECT_EQ(fields[1].name, "t") << type.cpp_name;
    for (std::size_t i = 0; i < type.fields.size(); ++i) {
      const FieldInfo& f = type.fields[i];
      const IdlField& d = fields[2 + i];
      EXPECT_EQ(d.name, f.name) << type.cpp_name << " field " << i;
      EXPECT_EQ(d.type, "double") << type.cpp_name << "." << f.name << ": the bus carries doubles";
      EXPECT_EQ(d.count, f.count) << type.cpp_name << "." << f.name;
      const std::string unit = f.unit;
      if (unit != "1" && unit != "enum") {
        EXPECT_NE(d.comment.find(unit), std::string::npos)
            << type.cpp_name << "." << f.name << ": the IDL comment '" << d.comment << "' does not state the unit "
            << unit;
      }
    }
    // After the signal's fields only the stamped types' seq and stamp_ns.
    for (std::size_t i = 2 + type.fields.size(); i < fields.size(); ++i) {
      EXPECT_TRUE(fields[i].name == "seq" || fields[i].name == "stamp_ns")
          << type.cpp_name << ": field '" << fields[i].name << "' is not in signals.hpp";
    }
  }
}

}  // namespace
}  // namespace omniexec
