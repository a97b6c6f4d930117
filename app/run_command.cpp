#include "app/run_command.hpp"

#include "app/creep_commands.hpp"
#include "app/dataset_io.hpp"
#include "app/fem_commands.hpp"
#include "app/prbm_commands.hpp"
#include "app/table.hpp"
#include "app/viz_commands.hpp"
#include "app/yaml_study.hpp"
#include "blm/sensor_selection.hpp"
#include "fem/library_versions.hpp"
#include "mesh/hinge_geometry.hpp"
#include "mesh/library_versions.hpp"
#include "viz/library_versions.hpp"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>
#include <fmt/format.h>
#include <nettle/base64.h>
#include <nettle/sha2.h>
#include <nettle/version.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <unistd.h>

namespace flexgrip::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* version = FLEXGRIP_VERSION;

std::string sha256(const std::string& text) {
  sha256_ctx c;
  sha256_init(&c);
  sha256_update(&c, text.size(), reinterpret_cast<const std::uint8_t*>(text.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&c, SHA256_DIGEST_SIZE, digest);
  std::string hex;
  for (std::uint8_t b : digest) hex += fmt::format("{:02x}", b);
  return hex;
}

std::string base64(const std::string& bytes) {
  std::string out(BASE64_ENCODE_RAW_LENGTH(bytes.size()), '\0');
  base64_encode_raw(reinterpret_cast<char*>(out.data()), bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError(p.string() + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& p, const std::string& content) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw IoError(p.string() + ": cannot write the file");
}

/// The study's own text: the file, or the embedded default.
std::string study_text(const GlobalOptions& g) {
  return g.study_path.empty() ? std::string(default_study_text()) : read_file(g.study_path);
}

/// The named top-level tables of a study, re-serialised: the inputs of a stage. A stage keyed
/// on {"material", "hinges"} is not invalidated by a new sensor noise.
std::string study_sections(const std::string& text, const std::vector<std::string>& names) {
  const toml::table t = toml::parse(text);
  std::ostringstream o;
  for (const auto& n : names)
    if (const toml::node* v = t.get(n)) {
      o << "[" << n << "]\n";
      if (const auto* tab = v->as_table())
        o << *tab << "\n";
      else if (const auto* arr = v->as_array())
        o << *arr << "\n";
    }
  return o.str();
}

/// Markdown headings two levels deeper, so a command's report nests under its stage (##).
std::string demote_headings(const std::string& md) {
  std::istringstream in(md);
  std::ostringstream out;
  std::string line;
  bool fence = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) fence = !fence;
    out << (!fence && !line.empty() && line[0] == '#' ? "##" + line : line) << "\n";
  }
  return out.str();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// GitHub-flavoured Markdown (tables) to an HTML body with cmark-gfm.
std::string markdown_to_html(const std::string& md) {
  cmark_gfm_core_extensions_ensure_registered();
  cmark_parser* parser = cmark_parser_new(CMARK_OPT_DEFAULT);
  for (const char* ext : {"table", "strikethrough", "autolink"})
    if (cmark_syntax_extension* e = cmark_find_syntax_extension(ext)) cmark_parser_attach_syntax_extension(parser, e);
  cmark_parser_feed(parser, md.data(), md.size());
  cmark_node* doc = cmark_parser_finish(parser);
  char* html = cmark_render_html(doc, CMARK_OPT_DEFAULT, cmark_parser_get_syntax_extensions(parser));
  std::string out(html);
  std::free(html);
  cmark_node_free(doc);
  cmark_parser_free(parser);
  return out;
}

/// A self-contained page: the report's HTML with every figures/*.png inlined as a data URI.
std::string html_page(const std::string& title, const std::string& md, const fs::path& root) {
  std::string body = markdown_to_html(md);
  const std::string marker = "src=\"figures/";
  for (std::size_t at = body.find(marker); at != std::string::npos; at = body.find(marker, at)) {
    const std::size_t start = at + 5, end = body.find('"', start);
    const std::string rel = body.substr(start, end - start);
    const std::string uri = "data:image/png;base64," + base64(read_file(root / rel));
    body.replace(start, end - start, uri);
    at = start + uri.size();
  }
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + title +
         "</title>\n<style>\n"
         "body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\n"
         "table{border-collapse:collapse;margin:1em 0;font-size:.9em;display:block;overflow-x:auto}\n"
         "th,td{border:1px solid #ccc;padding:.25em .6em}th{background:#f3f3f3}tr:nth-child(even){background:#fafafa}\n"
         "img{max-width:100%;border:1px solid #ddd}code,pre{background:#f5f5f5;font-size:.9em}pre{padding:.6em;overflow-x:auto}\n"
         "h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:2em}\n"
         "</style>\n</head>\n<body>\n" +
         body + "</body>\n</html>\n";
}

/// Removes a folder on destruction unless released: a failed run leaves nothing behind.
class Scratch {
public:
  explicit Scratch(fs::path p) : path_(std::move(p)) {}
  ~Scratch() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  void release() { path_.clear(); }
  [[nodiscard]] const fs::path& path() const { return path_; }

private:
  fs::path path_;
};

fs::path default_cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "flexgrip";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "flexgrip";
  return {};
}

void copy_tree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

/// What a stage leaves for the report: its Markdown (files are in its folder).
struct StageRecord {
  std::string name, title;
  std::string markdown;
  double seconds = 0.0;
  bool cached = false;
  std::string key;
  std::vector<std::string> files;
};

/// One stage's work: writes its files into `dir`, returns its Markdown.
using StageBody = std::function<std::string(Context& sub, const fs::path& dir)>;

struct StageSpec {
  std::string name, title;
  std::vector<std::string> inputs;  ///< study tables its results depend on; empty = the whole study
  double typical_seconds;           ///< for the progress estimate
  StageBody body;
};

/// A stage's error, re-thrown with the stage named and its original kind (for the exit code).
[[noreturn]] void rethrow_in_stage(const std::string& stage) {
  const std::string prefix = "run: stage " + stage + " failed, nothing written: ";
  try {
    throw;
  } catch (const IoError& e) {
    throw IoError(prefix + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(prefix + e.what());
  }
}

/// A command's output captured for the report: its stdout is the Markdown, its files go to dir.
std::string capture(Context& parent, const fs::path& dir, const std::function<ExitCode(Context&)>& command, const std::string& stage,
                    const blm::BlmModel* model = nullptr) {
  std::ostringstream out, err;
  Context sub{parent.global, parent.study, model ? *model : parent.model, out, err};
  sub.global.json = false;
  sub.global.out_dir = dir.string();
  const ExitCode code = command(sub);
  if (!parent.global.quiet) {  // the command's own progress, without its "wrote N files" into the scratch folder
    std::istringstream lines(err.str());
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("flexgrip: wrote ", 0) != 0) parent.err << line << "\n";
  }
  if (code == ExitCode::no_convergence)
    throw NoConvergence("run: stage " + stage + " did not converge, nothing written: " + err.str().substr(0, err.str().find('\n')));
  if (code != ExitCode::ok && code != ExitCode::infeasible)
    throw std::runtime_error("run: stage " + stage + " failed with exit code " + std::to_string(static_cast<int>(code)));
  return out.str();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The thesis beside flexgrip: Table VI, f̄, L_f's actuator column, Tables VII/VIII's λ1, the
/// control law's optimum (Tables II/III).
std::string thesis_comparison(const Context& ctx, const fs::path& root, const blm::BlmModel& thesis, const blm::BlmModel* regenerated) {
  std::ostringstream md;
  md << "## flexgrip beside the thesis\n\n";
  const auto vi = mesh::thesis_table_vi_stiffness();
  const auto hinge_json = [&](const char* stage) -> json {
    const fs::path p = root / stage / "hinges.json";
    return fs::exists(p) ? json::parse(read_file(p)) : json();
  };
  const json h2 = hinge_json("hinges"), h3 = hinge_json("hinges-3d");
  if (!h2.is_null() || !h3.is_null()) {
    Table t({"hinge", "thesis Table VI k [N·m/rad]", "2-D FEM K0", "ratio", "3-D FEM K0", "ratio"});
    for (std::size_t i = 0; i < ctx.study.hinges.size(); ++i) {
      const int id = ctx.study.hinges[i].id;
      if (id < 1 || id > 7) continue;
      const double k = vi[static_cast<std::size_t>(id - 1)];
      const auto value = [&](const json& j) -> std::optional<double> {
        if (j.is_null()) return std::nullopt;
        for (const auto& h : j["hinges"])
          if (h["id"].get<int>() == id) return h["small_angle_stiffness"].get<double>();
        return std::nullopt;
      };
      const auto a = value(h2), b = value(h3);
      t.add_row({std::to_string(id), fmt::format("{:.3f}", k), a ? fmt::format("{:.4f}", *a) : "—", a ? fmt::format("{:.3f}", *a / k) : "—",
                 b ? fmt::format("{:.4f}", *b) : "—", b ? fmt::format("{:.3f}", *b / k) : "—"});
    }
    md << "### Hinge stiffness (Table VI; its unit is N·m/rad, thesis-notes §4)\n\n" << t.markdown() << "\n";
  }
  if (regenerated) {
    Table t({"contact", "thesis f̄ [N]", "flexgrip PRBM f̄ [N]", "ratio", "thesis L_f (f_a) [N/N]", "flexgrip L_f (f_a)"});
    const char* names[] = {"f1 left proximal", "f2 left distal", "f3 right proximal", "f4 right distal", "f5 palm"};
    for (int i = 0; i < blm::n_contacts; ++i)
      t.add_row({names[i], fmt::format("{:.2f}", thesis.f_bar(i)), fmt::format("{:.2f}", regenerated->f_bar(i)),
                 fmt::format("{:.2f}", regenerated->f_bar(i) / thesis.f_bar(i)), fmt::format("{:.2f}", thesis.L_f(i, 2)),
                 fmt::format("{:.2f}", regenerated->L_f(i, 2))});
    md << "### Contact forces at x̄, ū (Appendix C) and the actuator's influence\n\n" << t.markdown() << "\n";
  }
  // λ1 of P_f at ū and the control optimum, on the thesis's matrices and on flexgrip's
  struct Ref {
    std::vector<int> ids;
    double lambda1;
  };
  const std::vector<Ref> refs{{{}, 16.07}, {{10}, 2.281}, {{2, 8, 10}, 0.0779}, {{8, 9, 10}, 0.0756}, {{5, 7, 10}, 0.582}};
  const auto opt = ctx.study.selection_options();
  const blm::MonteCarloSamples none;
  Table t({"sensors", "thesis λ1 [N²]", "flexgrip, thesis matrices", "flexgrip, regenerated"});
  std::optional<blm::SubsetEvaluation> a, b;  // {2, 8, 10}, kept for the control table
  for (const auto& r : refs) {
    const auto on_thesis = blm::evaluate_subset(thesis, ctx.study.prior(), ctx.study.sensors, r.ids, none, opt);
    std::optional<blm::SubsetEvaluation> on_regenerated;
    if (regenerated) on_regenerated = blm::evaluate_subset(*regenerated, ctx.study.prior(), ctx.study.sensors, r.ids, none, opt);
    t.add_row({r.ids.empty() ? "none" : id_list(r.ids), fmt::format("{:.4g}", r.lambda1), fmt::format("{:.4g}", on_thesis.eigenvalues_nominal(0)),
               on_regenerated ? fmt::format("{:.4g}", on_regenerated->eigenvalues_nominal(0)) : "—"});
    if (r.ids == std::vector<int>{2, 8, 10}) a = on_thesis, b = on_regenerated;
  }
  md << "### Largest force uncertainty, Tables VII/VIII (eigenvalues of P_f at ū; thesis-notes §3)\n\n" << t.markdown() << "\n";
  Table c({"sensors 2, 8, 10", "thesis (Tables II/III)", "flexgrip, thesis matrices", "flexgrip, regenerated"});
  const auto cell = [](const blm::ControlResult& r, bool force) {
    if (r.status != blm::ControlStatus::feasible) return std::string("infeasible");
    return fmt::format("{:.2f}", force ? r.external_force : r.actuator_force);
  };
  c.add_row({"vertical pull-out f_e,y [N]", "5.1", cell(a->control_y, true), b ? cell(b->control_y, true) : "—"});
  c.add_row({"  at f_a [N]", "36.6", cell(a->control_y, false), b ? cell(b->control_y, false) : "—"});
  c.add_row({"horizontal f_e,x [N]", "11.6", cell(a->control_x, true), b ? cell(b->control_x, true) : "—"});
  c.add_row({"  at f_a [N]", "24.3", cell(a->control_x, false), b ? cell(b->control_x, false) : "—"});
  md << "### The control law's optimum (s = " << fmt::format("{:g}", ctx.study.control_options().z_score)
     << ")\n\n" << c.markdown()
     << "\nflexgrip follows thesis-notes §2 (signs of L_f corrected, the safety factor applied once), so the thesis's own\n"
        "numbers are not expected to the last digit; the regenerated column is flexgrip's PRBM of the reconstructed gripper.\n\n";
  return md.str();
}

}  // namespace

const std::vector<std::string>& run_stage_names() {
  static const std::vector<std::string> names{"hinges", "hinges-3d", "creep", "blm", "sensors", "sensors-regenerated", "control", "figures"};
  return names;
}

ExitCode run_whole_study(Context& ctx, const RunArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  const fs::path target = ctx.global.out_dir.empty() ? fs::path("flexgrip-out") : fs::path(ctx.global.out_dir);
  std::set<std::string> wanted;
  if (!a.stages.empty()) {
    std::stringstream list(a.stages);
    for (std::string id; std::getline(list, id, ',');) {
      if (std::find(run_stage_names().begin(), run_stage_names().end(), id) == run_stage_names().end()) {
        std::string all;
        for (const auto& n : run_stage_names()) all += (all.empty() ? "" : ", ") + n;
        throw std::invalid_argument("--stages: \"" + id + "\" is not valid; expected a comma-separated list of " + all);
      }
      wanted.insert(id);
    }
  }
  const auto enabled = [&](const std::string& n) { return wanted.empty() || wanted.count(n) > 0; };
  const std::string text = study_text(ctx.global);
  const std::string input_hash = sha256(text);
  fs::path cache = a.cache_dir.empty() ? default_cache_dir() : fs::path(a.cache_dir);

  // everything is written under a scratch folder next to the target, renamed at the end
  const fs::path parent = fs::absolute(target).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent)) throw IoError(target.string() + ": the folder above it cannot be created");
  Scratch scratch(parent / ("." + target.filename().string() + ".run-" + std::to_string(::getpid())));
  fs::remove_all(scratch.path(), ec);
  fs::create_directories(scratch.path(), ec);
  if (ec) throw IoError(target.string() + ": cannot create a folder next to it (" + ec.message() + ")");
  const fs::path root = scratch.path();

  // the regenerated BLM, made once for the stages that use it
  std::optional<blm::BlmModel> regenerated;
  // the regenerated BLM: the blm stage's dataset.json when it ran (or came from the cache),
  // otherwise solved here once
  const auto regenerated_model = [&]() -> const blm::BlmModel& {
    if (!regenerated) {
      const fs::path written = root / "blm" / "dataset.json";
      regenerated = fs::exists(written) ? load_dataset(written.string()) : regenerate_blm(ctx.study);
    }
    return *regenerated;
  };

  const blm::BlmModel thesis_dataset = load_dataset("thesis");
  std::vector<StageSpec> specs;
  const std::vector<std::string> fem_inputs{"material", "hinges", "creep"};
  specs.push_back({"hinges", "Hinge stiffness — 2-D nonlinear FEM", fem_inputs, 2.0, [&](Context& c, const fs::path& dir) {
                     HingesArgs h;
                     h.vtu = true;
                     return capture(c, dir, [&](Context& s) { return run_hinges(s, h); }, "hinges");
                   }});
  specs.push_back({"hinges-3d", "Hinge stiffness — 3-D FEM (T10)", fem_inputs, 45.0, [&](Context& c, const fs::path& dir) {
                     HingesArgs h;
                     h.model = "3d";
                     h.vtu = true;
                     h.axial_loads = "none";
                     h.support_angles = "0deg";
                     return capture(c, dir, [&](Context& s) { return run_hinges(s, h); }, "hinges-3d");
                   }});
  specs.push_back({"creep", "Creep and relaxation", {}, 2.0, [&](Context& c, const fs::path& dir) {
                     CreepArgs table, hold;
                     hold.action = "hold";
                     std::string md = capture(c, dir / "table", [&](Context& s) { return run_creep(s, table); }, "creep");
                     md += "\n" + capture(c, dir / "hold", [&](Context& s) { return run_creep(s, hold); }, "creep");
                     CreepArgs fem;  // one hinge's creep in the viscoelastic FEM against its spring
                     fem.action = "fem";
                     fem.moment = "5 N*mm";
                     md += "\n" + capture(c, dir / "fem", [&](Context& s) { return run_creep(s, fem); }, "creep");
                     return md;
                   }});
  specs.push_back({"blm", "The gripper's PRBM and the regenerated BLM", {}, 3.0, [&](Context& c, const fs::path& dir) {
                     BlmArgs b;
                     return capture(c, dir, [&](Context& s) { return run_blm(s, b); }, "blm");
                   }});
  specs.push_back({"sensors", "Sensor selection on the thesis's matrices (Tables VII/VIII)", {}, 2.0, [&](Context& c, const fs::path& dir) {
                     SensorsArgs s;
                     return capture(c, dir, [&](Context& x) { return run_sensors(x, s); }, "sensors", &thesis_dataset);
                   }});
  specs.push_back({"sensors-regenerated", "Sensor selection on the regenerated matrices", {}, 3.0, [&](Context& c, const fs::path& dir) {
                     SensorsArgs s;
                     return capture(c, dir, [&](Context& x) { return run_sensors(x, s); }, "sensors-regenerated", &regenerated_model());
                   }});
  specs.push_back({"control", "Control cases (Table III)", {}, 1.0, [&](Context& c, const fs::path& dir) {
                     CasesArgs k;
                     std::string md = capture(c, dir / "thesis", [&](Context& x) { return run_cases(x, k); }, "control", &thesis_dataset);
                     md += "\n" + capture(c, dir / "regenerated", [&](Context& x) { return run_cases(x, k); }, "control", &regenerated_model());
                     return md;
                   }});
  specs.push_back({"figures", "Figures", {}, 20.0, [&](Context& c, const fs::path& dir) {
                     std::ostringstream md;
                     fs::create_directories(dir);
                     const std::vector<std::pair<std::string, std::string>> plots{
                         {"stiffness", "Tangent stiffness of every hinge over ±20° (2-D FEM)"},
                         {"moment", "Moment of every hinge over ±20° (2-D FEM)"},
                         {"strain", "Peak strain over the stroke and the allowable strain"},
                         {"creep", "Relaxation of each hinge's fitted viscoelastic spring"},
                         {"blm", "Thesis Fig. 11: PRBM contact forces against the linear and bi-linear models"},
                         {"sensors", "Sensor subsets ranked by the admissible pull-out force"},
                         {"control", "The control law's feasible region (thesis Fig. 6)"}};
                     for (const auto& [what, caption] : plots) {
                       PlotArgs p;
                       p.what = what;
                       p.out = (dir / (what + ".png")).string();
                       p.width = 1200;
                       p.height = 900;
                       (void)capture(c, dir, [&](Context& x) { return run_plot(x, p); }, "figures");
                       md << "![" << caption << "](figures/" << what << ".png)\n\n*" << caption << ".*\n\n";
                     }
                     RenderArgs r;
                     r.what = "hinge";
                     r.id = 3;
                     r.angle = "15deg";
                     r.out = (dir / "hinge3_von_mises.png").string();
                     r.width = 1200;
                     r.height = 900;
                     (void)capture(c, dir, [&](Context& x) { return run_render(x, r); }, "figures");
                     md << "![Hinge 3 at 15°, von Mises stress](figures/hinge3_von_mises.png)\n\n*Hinge 3 rotated 15° (3-D T10 FEM), "
                           "von Mises stress.*\n\n";
                     r.what = "gripper";
                     r.out = (dir / "gripper.png").string();
                     (void)capture(c, dir, [&](Context& x) { return run_render(x, r); }, "figures");
                     md << "![The gripper holding the nominal object at f_a = 20 N](figures/gripper.png)\n\n*The gripper (PRBM) "
                           "holding the nominal object at f_a = 20 N, contact forces drawn.*\n\n";
                     return md.str();
                   }});

  double typical_total = 0.0;
  for (const auto& s : specs)
    if (enabled(s.name)) typical_total += s.typical_seconds;
  std::vector<StageRecord> records;
  double typical_done = 0.0;
  const char* fail = std::getenv("FLEXGRIP_TEST_FAIL_STAGE");  // fault injection for the tests
  int index = 0, count = 0;
  for (const auto& s : specs) count += enabled(s.name) ? 1 : 0;
  for (const auto& s : specs) {
    if (!enabled(s.name)) continue;
    ++index;
    const double elapsed = seconds_since(t_start);
    if (!ctx.global.quiet) {
      const std::string eta =
          typical_done > 0.0 ? fmt::format(", about {:.0f} s to go", elapsed / typical_done * (typical_total - typical_done)) : "";
      ctx.err << fmt::format("flexgrip: run [{}/{}] {} — {} ({:.1f} s elapsed{})\n", index, count, s.name, s.title, elapsed, eta);
    }
    StageRecord rec;
    rec.name = s.name;
    rec.title = s.title;
    const std::string inputs =
        s.inputs.empty() ? text : study_sections(is_yaml_path(ctx.global.study_path) ? toml_from_yaml(text, ctx.study.source).toml : text, s.inputs);
    rec.key = sha256(fmt::format("flexgrip {}\nstage {}\n{}", version, s.name, inputs));
    const fs::path dir = root / (s.name == "figures" ? "figures" : s.name);
    const fs::path cached = cache.empty() ? fs::path() : cache / (s.name + "-" + rec.key);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (fail && s.name == fail) throw std::runtime_error("injected failure (FLEXGRIP_TEST_FAIL_STAGE)");
      if (!a.no_cache && !cached.empty() && fs::exists(cached / ".section.md")) {
        copy_tree(cached, dir);
        rec.markdown = read_file(dir / ".section.md");
        fs::remove(dir / ".section.md");
        rec.cached = true;
      } else {
        rec.markdown = s.body(ctx, dir);
        if (!cached.empty()) {  // store: into a scratch folder, renamed into place
          const fs::path tmp = cache / (".tmp-" + s.name + "-" + std::to_string(::getpid()));
          std::error_code cec;
          fs::remove_all(tmp, cec);
          try {
            copy_tree(dir, tmp);
            write_file(tmp / ".section.md", rec.markdown);
            fs::remove_all(cached, cec);
            fs::rename(tmp, cached, cec);
          } catch (const std::exception&) {
            // an unwritable cache costs a recompute next time, nothing more
          }
          fs::remove_all(tmp, cec);
        }
      }
    } catch (const NoConvergence&) {
      throw;
    } catch (...) {
      rethrow_in_stage(s.name);
    }
    rec.seconds = seconds_since(t0);
    typical_done += s.typical_seconds;
    if (fs::exists(dir))
      for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) rec.files.push_back(fs::relative(e.path(), root).generic_string());
    std::sort(rec.files.begin(), rec.files.end());
    if (!ctx.global.quiet)
      ctx.err << fmt::format("flexgrip: run [{}/{}] {} {} in {:.1f} s\n", index, count, s.name, rec.cached ? "reused from the cache" : "done",
                             rec.seconds);
    records.push_back(std::move(rec));
  }

  // the report
  const double total = seconds_since(t_start);
  std::ostringstream md;
  md << "# flexgrip study: " << ctx.study.name << "\n\n"
     << fmt::format("flexgrip {}, study {} (SHA-256 {}…), {} UTC. {} stages in {:.1f} s{}.\n\n", version, ctx.study.source,
                    input_hash.substr(0, 12), utc_now(), records.size(), total,
                    std::count_if(records.begin(), records.end(), [](const auto& r) { return r.cached; }) > 0 ? " (some reused from the cache)"
                                                                                                              : "");
  Table st({"stage", "what", "time [s]", "cached", "files"});
  for (const auto& r : records)
    st.add_row({r.name, r.title, fmt::format("{:.2f}", r.seconds), r.cached ? "yes" : "no", std::to_string(r.files.size())});
  md << st.markdown() << "\n"
     << "Every table below has its data beside this report (Markdown, JSON, CSV in the stage's folder); the deformed hinges are in\n"
        "`hinges/*.vtu` and `hinges-3d/*.vtu` for ParaView. The Prony series is "
     << (ctx.study.prony_source == "assumed" ? "ASSUMED (no public PA2200 creep data exist)" : ctx.study.prony_source) << ".\n\n";
  md << thesis_comparison(ctx, root, thesis_dataset, enabled("blm") || enabled("sensors-regenerated") || enabled("control") ? &regenerated_model() : nullptr);
  for (const auto& r : records) md << "## " << r.title << "\n\n" << demote_headings(r.markdown) << "\n";
  const std::string report = md.str();
  write_file(root / "report.md", report);
  write_file(root / "report.html", html_page("flexgrip study: " + ctx.study.name, report, root));

  json libs = json::object();
  for (const auto& v : {mesh::library_versions(), fem::library_versions(), viz::library_versions()})
    for (const auto& [k, val] : v) libs[k] = val;
  libs["fmt"] = fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  libs["nlohmann_json"] = fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH);
  libs["toml++"] = fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH);
  libs["cmark-gfm"] = cmark_version_string();
  libs["nettle"] = fmt::format("{}.{}", NETTLE_VERSION_MAJOR, NETTLE_VERSION_MINOR);
  json stages = json::array();
  for (const auto& r : records)
    stages.push_back({{"name", r.name}, {"seconds", r.seconds}, {"cached", r.cached}, {"input_hash", r.key}, {"files", r.files}});
  const json manifest = {{"flexgrip_version", version}, {"created", utc_now()}, {"study", ctx.study.source}, {"study_name", ctx.study.name},
                         {"input_hash", input_hash}, {"input_hash_algorithm", "sha256"}, {"dataset", ctx.model.name},
                         {"libraries", libs}, {"stages", stages}, {"total_seconds", seconds_since(t_start)},
                         {"cache", cache.empty() ? json(nullptr) : json(cache.string())}};
  write_file(root / "manifest.json", manifest.dump(2) + "\n");

  // into place: the old folder out of the way, the new one renamed in, the old one removed
  const fs::path old = parent / ("." + target.filename().string() + ".old-" + std::to_string(::getpid()));
  if (fs::exists(target)) {
    if (!fs::is_directory(target)) throw IoError(target.string() + ": exists and is not a folder");
    fs::rename(target, old, ec);
    if (ec) throw IoError(target.string() + ": cannot replace the folder (" + ec.message() + ")");
  }
  fs::rename(root, target, ec);
  if (ec) {
    std::error_code back;
    if (fs::exists(old)) fs::rename(old, target, back);
    throw IoError(target.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  scratch.release();
  fs::remove_all(old, ec);
  if (ctx.global.json)
    ctx.out << manifest.dump(2) << "\n";
  else
    ctx.out << fmt::format("Report: {}/report.md and report.html ({} stages, {:.1f} s; manifest.json lists every file)\n", target.string(),
                           records.size(), total);
  return ExitCode::ok;
}

}  // namespace flexgrip::app
