#pragma once
// Writes a model header (the form of lib/include/minorctl/models/*.hpp) from a SerialChain and
// its masks: NAME_chain<Scalar>(), NAME_minor_mask<M>(), NAME<M, Scalar>(). Every number is
// printed with %.17g, so the header holds exactly the doubles the tool computed the masks with.
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minor_mask.hpp"
#include "minorctl/core/spatial/serial_chain.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl::tools {

// The literal of one number in the generated code; infinity (a joint without a limit) as a name.
inline std::string scalar_literal(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "s(%.17g)", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

// "{s(a), s(b), ...}" as the right-hand side of `lead`, wrapped to 100 columns with a
// continuation indent.
template <std::size_t K>
std::string assignment(const std::string& lead, const std::array<double, K>& values,
                       const std::string& tail = ";") {
  std::string out = lead + "{";
  std::size_t column = out.size();
  for (std::size_t i = 0; i < K; ++i) {
    std::string item = scalar_literal(values[i]) + (i + 1 < K ? "," : "}");
    const std::size_t width =
        item.size() + (i + 1 < K ? 0 : tail.size());  // the tail stays on the last line
    if (column + 1 + width > 100) {
      out += "\n     ";
      column = 5;
    } else if (i > 0) {
      out += " ";
      ++column;
    }
    out += item;
    column += item.size();
  }
  return out + tail + "\n";
}

// A comment paragraph wrapped to 100 columns at spaces.
inline std::string comment(const std::string& text, const std::string& indent = "") {
  std::string out, line = "//" + indent;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (line.size() + 1 + word.size() > 100 && line.size() > 2 + indent.size()) {
      out += line + "\n";
      line = "//" + indent + "  ";
    }
    line += " " + word;
    start = end + 1;
  }
  return out + line + "\n";
}

// "{1, 2, 3}": a joint subset, 1-based as the docs and the tool's output write it.
template <std::size_t M>
std::string subset_label(const std::array<int, M>& subset, int base = 1) {
  std::string out = "{";
  for (std::size_t i = 0; i < M; ++i) out += (i ? ", " : "") + std::to_string(subset[i] + base);
  return out + "}";
}

// The mask as code, one piece per call: MinorMask<N, M>::all(), then leave_out_containing(j) for
// each joint all of whose minors are left out, leave_out({...}) for the rest (0-based joints, as
// MinorMask takes them).
template <int N, int M>
std::vector<std::string> mask_expression(const MinorMask<N, M>& mask) {
  using S = Subsets<N, M>;
  std::vector<std::string> out{"MinorMask<" + std::to_string(N) + ", " + std::to_string(M) +
                               ">::all()"};
  MinorMask<N, M> built = MinorMask<N, M>::all();
  for (int j = 0; j < N; ++j) {
    bool all_out = true;
    for (int c = 0; c < S::kCount; ++c) {
      for (int k : S::kAll[c]) all_out = all_out && (k != j || !mask.kept[c]);
    }
    if (all_out) {
      out.push_back(".leave_out_containing(" + std::to_string(j) + ")");
      built = built.leave_out_containing(j);
    }
  }
  for (int c = 0; c < S::kCount; ++c) {
    if (!mask.kept[c] && built.kept[c])
      out.push_back(".leave_out(" + subset_label(S::kAll[c], 0) + ")");
  }
  return out;
}

// What the header's comment says about one task dimension.
template <int N, int M>
std::string mask_comment(const MinorMask<N, M>& mask,
                         const Vec<double, binomial(N, M)>& largest_ratio) {
  using S = Subsets<N, M>;
  const int left_out = S::kCount - mask.kept_count();
  std::string out = "//   M = " + std::to_string(M) + ": " + std::to_string(left_out) + " of " +
                    std::to_string(S::kCount) + " left out";
  std::string line;
  for (int c = 0; c < S::kCount; ++c) {
    if (mask.kept[c]) continue;
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, " %.1e", largest_ratio[c]);
    const std::string item = subset_label(S::kAll[c]) + ratio;
    if (line.size() + item.size() > 88) {
      out += "\n//     " + line;
      line.clear();
    }
    line += (line.empty() ? "" : ", ") + item;
  }
  if (!line.empty()) out += "\n//     " + line;
  return out + "\n";
}

struct HeaderSource {
  std::string name;       // C++ identifier: NAME_chain, NAME_minor_mask, NAME
  std::string urdf_file;  // as named in the comment (the file name, no directories)
  std::string base, tip;
  std::vector<std::string> joint_names, child_links;
  std::vector<std::string> folded, tool_joints, merged_links, base_links;
  int poses = 0;
  double q_lo_rad = 0, q_hi_rad = 0, threshold = 0;
};

// One task dimension's mask as code and as the comment that says what it leaves out.
struct MaskCode {
  std::vector<std::string> expression;
  std::string comment;
};

// "<indent>return <expression>;" on one line, or one call a line when that is over 100 columns.
inline std::string return_statement(const std::string& indent,
                                    const std::vector<std::string>& calls) {
  std::string one_line = indent + "return ";
  for (const auto& c : calls) one_line += c;
  if (one_line.size() + 1 <= 100) return one_line + ";\n";
  std::string out = indent + "return " + calls.front();
  for (std::size_t i = 1; i < calls.size(); ++i) out += "\n" + indent + "    " + calls[i];
  return out + ";\n";
}

template <int N, int M>
MaskCode mask_code(const MinorMask<N, M>& mask, const Vec<double, binomial(N, M)>& largest_ratio) {
  return {mask_expression<N, M>(mask), mask_comment<N, M>(mask, largest_ratio)};
}

// The header text. pose is empty for N <= 6: a pose task (M = 6) is redundant only from 7 joints.
template <int N>
std::string model_header(const HeaderSource& src, const SerialChain<N, double>& chain,
                         const MaskCode& position, const std::optional<MaskCode>& pose) {
  const std::string n = std::to_string(N);
  std::string h;
  auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
    return out.empty() ? std::string("none") : out;
  };
  h += "#pragma once\n";
  h += comment("Generated by minorctl-model from " + src.urdf_file + ", chain " + src.base +
               " -> " + src.tip + ".");
  h += "// Do not edit; regenerate with\n";
  h += "//   minorctl-model --urdf " + src.urdf_file + " --base " + src.base + " --tip " + src.tip +
       "\n";
  h += "//     --name " + src.name + " --header " + src.name + ".hpp\n";
  h += comment(n + " revolute joints: " + list(src.joint_names) + ".");
  h += comment("Fixed joints folded into the next joint's origin: " + list(src.folded) +
               "; into the tool frame: " + list(src.tool_joints) + ".");
  if (!src.merged_links.empty()) {
    h += comment("Links on fixed joints, their inertia added to the moving link they hang on: " +
                 list(src.merged_links) + ".");
  }
  if (!src.base_links.empty()) {
    h += comment("Links welded to the base (no part in the dynamics): " + list(src.base_links) +
                 ".");
  }
  h += "// Gravity 9.81 m/s^2 along -z of the base (a URDF has no gravity).\n";
  char sampling[400];
  std::snprintf(sampling, sizeof sampling,
                "Minors left out of H (Eq. 7): |minor| / L^M below %g at each of %d poses, q "
                "uniform in [%g, %g] "
                "rad (find_structural_zeros); 1-based joint subsets, with the largest ratio seen:",
                src.threshold, src.poses, src.q_lo_rad, src.q_hi_rad);
  h += comment(sampling);
  h += position.comment;
  if (pose) h += pose->comment;
  h += "#include <limits>\n\n#include \"minorctl/core/spatial/serial_arm.hpp\"\n\n";
  h += "namespace minorctl::models {\n\n";

  bool any_inf = false;
  for (const auto& j : chain.joints) {
    any_inf = any_inf || std::isinf(j.limits.q_min_rad) || std::isinf(j.limits.q_max_rad) ||
              std::isinf(j.limits.dq_max_radps) || std::isinf(j.limits.torque_max_Nm);
  }
  h += "template <typename Scalar = double>\nconstexpr SerialChain<" + n + ", Scalar> " + src.name +
       "_chain() {\n";
  h += "  auto s = [](double v) { return static_cast<Scalar>(v); };\n";
  if (any_inf)
    h += "  constexpr Scalar inf = std::numeric_limits<Scalar>::infinity();  // no limit\n";
  h += "  SerialChain<" + n + ", Scalar> c;\n";
  for (int i = 0; i < N; ++i) {
    const auto& j = chain.joints[i];
    const std::string p = "  c.joints[" + std::to_string(i) + "].";
    h += "  // " + src.joint_names[i] + " -> " + src.child_links[i] + "\n";
    h += assignment(p + "origin.R = ", j.origin.R, ";  // row-major");
    h += assignment(p + "origin.p = ", j.origin.p);
    h += assignment(p + "axis = ", j.axis);
    h += p + "link.mass_kg = " + scalar_literal(j.link.mass_kg) + ";\n";
    h += assignment(p + "link.com_m = ", j.link.com_m);
    h += assignment(p + "link.inertia_kgm2 = ", j.link.inertia_kgm2, ";  // xx yy zz xy xz yz");
    h += assignment(p + "limits = ",
                    std::array<double, 4>{j.limits.q_min_rad, j.limits.q_max_rad,
                                          j.limits.dq_max_radps, j.limits.torque_max_Nm},
                    ";  // q min, q max, dq max, torque max");
  }
  h += assignment("  c.tool.R = ", chain.tool.R);
  h += assignment("  c.tool.p = ", chain.tool.p);
  h += assignment("  c.gravity_mps2 = ", chain.gravity_mps2);
  h += "  return c;\n}\n\n";

  h += "template <int M>\nconstexpr MinorMask<" + n + ", M> " + src.name + "_minor_mask() {\n";
  if (pose) {
    h += "  static_assert(M == 3 || M == 6, \"the task is the tool position (M = 3) or its pose (M "
         "= 6)\");\n";
    h +=
        "  if constexpr (M == 6) {\n" + return_statement("    ", pose->expression) + "  } else {\n";
    h += return_statement("    ", position.expression) + "  }\n}\n\n";
  } else {
    h += "  static_assert(M == 3, \"" + n +
         " joints: only the position task (M = 3) is redundant\");\n";
    h += return_statement("  ", position.expression) + "}\n\n";
  }
  h += "template <int M, typename Scalar = double>\nconstexpr SerialArm<" + n + ", M, Scalar> " +
       src.name + "() {\n";
  h += "  return SerialArm<" + n + ", M, Scalar>(" + src.name + "_chain<Scalar>(), " + src.name +
       "_minor_mask<M>());\n";
  h += "}\n\n}  // namespace minorctl::models\n";
  return h;
}

}  // namespace minorctl::tools
