// Tests of the report (src/report, docs/report.md): the files `bipedsim run` and `bipedsim
// report` write are valid and hold what they name, the page loads nothing from the network and
// renders in headless Chromium, the pictures follow the log, `bipedsim plot`, the CSV reader,
// the progress bar and the missing-program message.
#include <gtest/gtest.h>

#include <cairo.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "report/animation.hpp"
#include "io/background_rows.hpp"
#include "io/csv.hpp"
#include "io/external_tool.hpp"
#include "report/figures.hpp"
#include "report/html_report.hpp"
#include "report/progress.hpp"
#include "report/robot_drawing.hpp"
#include "report/run_progress.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bipedsim;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const std::string kStand = (kRoot / "examples" / "scenarios" / "paper_stand.yaml").string();

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("bipedsim_report_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command line, capturing stdout and stderr (never a terminal: no progress bar).
Outcome shell(const std::string& command_line, const fs::path& io_dir) {
  const fs::path out = io_dir / "stdout.txt", err = io_dir / "stderr.txt";
  const std::string command = command_line + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

Outcome bipedsim(const std::string& args, const fs::path& io_dir) {
  return shell(std::string("'") + BIPEDSIM_EXECUTABLE + "' " + args, io_dir);
}

bool starts_with_bytes(const fs::path& path, const std::string& magic) {
  return slurp(path).compare(0, magic.size(), magic) == 0;
}

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16..23).
std::pair<int, int> png_size(const fs::path& path) {
  const std::string b = slurp(path);
  if (b.size() < 24) return {0, 0};
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(b[at]) << 24) | (static_cast<unsigned char>(b[at + 1]) << 16) |
           (static_cast<unsigned char>(b[at + 2]) << 8) | static_cast<unsigned char>(b[at + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

const std::string kPngMagic = "\x89PNG\r\n\x1a\n";

// Whether `text` is well-formed XML: every tag closed in order, attributes quoted, comments,
// CDATA, processing instructions and the DOCTYPE skipped. Returns "" or what is wrong.
std::string xml_problem(const std::string& text) {
  std::vector<std::string> open;
  std::size_t i = 0;
  int elements = 0;
  while (true) {
    const std::size_t lt = text.find('<', i);
    if (lt == std::string::npos) break;
    auto skip_to = [&](const char* end) {
      const std::size_t at = text.find(end, lt);
      return at == std::string::npos ? at : at + std::char_traits<char>::length(end);
    };
    std::size_t next;
    if (text.compare(lt, 4, "<!--") == 0) next = skip_to("-->");
    else if (text.compare(lt, 9, "<![CDATA[") == 0) next = skip_to("]]>");
    else if (text.compare(lt, 2, "<?") == 0) next = skip_to("?>");
    else if (text.compare(lt, 2, "<!") == 0) next = skip_to(">");
    else {
      // A tag: scan to its '>' outside quotes.
      std::size_t j = lt + 1;
      char quote = 0;
      for (; j < text.size(); ++j) {
        if (quote) { if (text[j] == quote) quote = 0; }
        else if (text[j] == '"' || text[j] == '\'') quote = text[j];
        else if (text[j] == '>') break;
      }
      if (j >= text.size()) return "unterminated tag at " + std::to_string(lt);
      std::string tag = text.substr(lt + 1, j - lt - 1);
      const bool closing = !tag.empty() && tag.front() == '/';
      const bool self_closing = !tag.empty() && tag.back() == '/';
      std::string name = tag.substr(closing ? 1 : 0);
      name = name.substr(0, name.find_first_of(" \t\r\n/"));
      if (name.empty()) return "empty tag name at " + std::to_string(lt);
      if (closing) {
        if (open.empty() || open.back() != name) return "</" + name + "> does not close <" +
                                                         (open.empty() ? "" : open.back()) + ">";
        open.pop_back();
      } else if (!self_closing) {
        open.push_back(name);
      }
      ++elements;
      next = j + 1;
    }
    if (next == std::string::npos) return "unterminated markup at " + std::to_string(lt);
    i = next;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  if (elements == 0) return "no elements";
  return "";
}

// Frames of a video's first stream, counted by decoding (ffprobe -count_frames).
int video_frames(const fs::path& video, const fs::path& io_dir) {
  const Outcome o = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=nb_read_frames -of default=nokey=1:noprint_wrappers=1 '" +
                              video.string() + "'",
                          io_dir);
  return o.exit_code == 0 ? std::atoi(o.out.c_str()) : -1;
}

// Every src="..." and href="..." of a page.
std::vector<std::string> page_references(const std::string& html) {
  // A plain scan, not std::regex: GCC 12 warns inside <regex> under the sanitizers.
  std::vector<std::string> refs;
  for (const std::string attribute : {" src=\"", " href=\""})
    for (std::size_t at = html.find(attribute); at != std::string::npos;
         at = html.find(attribute, at + 1)) {
      const std::size_t begin = at + attribute.size();
      refs.push_back(html.substr(begin, html.find('"', begin) - begin));
    }
  return refs;
}

// The page loads nothing from the network, and every local file it names exists in `dir`.
void expect_page_self_contained(const fs::path& dir) {
  const std::string html = slurp(dir / "report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  // Written as XHTML-compatible HTML, so the same well-formedness check applies.
  EXPECT_EQ(xml_problem(html.substr(html.find("<html"))), "");
  const std::vector<std::string> refs = page_references(html);
  EXPECT_GE(refs.size(), 5u);
  for (const std::string& ref : refs) {
    if (ref.rfind("data:", 0) == 0 || ref.rfind("#", 0) == 0) continue;
    EXPECT_EQ(ref.find(':'), std::string::npos) << "not a relative path: " << ref;
    EXPECT_NE(ref.rfind("/", 0), 0u) << "absolute path: " << ref;
    EXPECT_TRUE(fs::exists(dir / ref)) << "missing: " << ref;
  }
}

// The paper's stand for `duration_s` into `dir`, without the report.
void simulate_stand(const fs::path& dir, double duration_s) {
  const Outcome o = bipedsim("run '" + kStand + "' --out '" + dir.string() + "' --set duration_s=" +
                                 std::to_string(duration_s) + " --no-report",
                             dir);
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
}

// --------------------------------------------------------------------------------------------

TEST(Report, RunWritesValidFiguresAnimationSnapshotsAndPage) {
  const fs::path dir = temp_dir("run");
  const double duration_s = 1.0, fps = 20.0;
  const Outcome o = bipedsim("run '" + kStand + "' --out '" + dir.string() +
                                 "' --set duration_s=1 --video-size 320x180 --fps 20",
                             dir);
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("report: "), std::string::npos) << o.out;
  // Not a terminal: no progress bar at all.
  EXPECT_EQ(o.err.find("elapsed"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find('\r'), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(dir / "model.yaml"));

  // Figures: the standard set for this model, each PNG and SVG, holding every series it names.
  const Model model = load_model((dir / "model.yaml").string());
  const std::vector<std::string> columns = read_csv_header(dir / "log.csv");
  const std::vector<FigureSpec> figures = standard_figures(model, columns);
  ASSERT_EQ(figures.size(), 6u + 2u + 2u);  // joints, feet, com/cop, tracking
  for (const FigureSpec& f : figures) {
    const fs::path png = dir / "figures" / (f.name + ".png");
    const fs::path svg = dir / "figures" / (f.name + ".svg");
    ASSERT_TRUE(starts_with_bytes(png, kPngMagic)) << png;
    EXPECT_EQ(png_size(png).first, 1000) << png;
    EXPECT_GT(png_size(png).second, 200) << png;
    const std::string svg_text = slurp(svg);
    EXPECT_EQ(xml_problem(svg_text), "") << svg;
    EXPECT_NE(svg_text.find("<svg"), std::string::npos) << svg;
    for (const PlotPanel& panel : f.panels) {
      EXPECT_NE(svg_text.find(panel.y_label), std::string::npos) << f.name << ": " << panel.y_label;
      for (const PlotSeries& s : panel.series)
        EXPECT_NE(svg_text.find(s.title), std::string::npos) << f.name << ": " << s.title;
    }
    EXPECT_NE(svg_text.find("time (s)"), std::string::npos) << f.name;
    // The data it was drawn from, beside its script: the figure's columns at no more rows than
    // the log has (a 1 s log at 1 kHz has fewer rows than 1000 px can reduce, so no bound here;
    // figure_data_test checks the reduction).
    const CsvTable data = read_csv_table(dir / "figures" / (f.name + ".csv"));
    EXPECT_EQ(data.columns.front(), "time_s") << f.name;
    EXPECT_LE(data.rows(), read_csv_table(dir / "log.csv").rows()) << f.name;
    EXPECT_NE(slurp(dir / "figures" / (f.name + ".gp")).find("figures/" + f.name + ".csv"),
              std::string::npos) << f.name;
  }
  // `cd DIR && gnuplot figures/<name>.gp` redraws a figure from the folder alone.
  fs::remove(dir / "figures" / "com_cop.png");
  EXPECT_EQ(shell("cd '" + dir.string() + "' && gnuplot figures/com_cop.gp", dir).exit_code, 0);
  EXPECT_EQ(png_size(dir / "figures" / "com_cop.png").first, 1000);
  const std::string ankle = slurp(dir / "figures" / "joint_ankle_r.svg");
  for (const char* title : {"desired ankle_r", "torque ankle_r", "measured ankle_r", "torque (N·m)"})
    EXPECT_NE(ankle.find(title), std::string::npos) << title;
  const std::string foot = slurp(dir / "figures" / "contact_foot_r.svg");
  for (const char* title : {"normal heel_r", "normal center_r", "normal toe_r", "friction foot_r"})
    EXPECT_NE(foot.find(title), std::string::npos) << title;

  // Animation: the frames the duration and rate call for, at the size asked for; the GIF.
  EXPECT_EQ(video_frames(dir / "animation.mp4", dir), animation_frame_count(duration_s, fps, 1.0));
  EXPECT_EQ(animation_frame_count(duration_s, fps, 1.0), 21);
  const Outcome size = shell("ffprobe -v error -select_streams v:0 -show_entries stream=width,height "
                             "-of csv=p=0 '" + (dir / "animation.mp4").string() + "'", dir);
  EXPECT_EQ(size.out.substr(0, 7), "320,180") << size.out;
  ASSERT_TRUE(starts_with_bytes(dir / "animation.gif", "GIF89a"));
  EXPECT_GT(fs::file_size(dir / "animation.gif"), 1000u);
  EXPECT_GT(video_frames(dir / "animation.gif", dir), 5);

  // Snapshots: eight panels side by side.
  ASSERT_TRUE(starts_with_bytes(dir / "snapshots.png", kPngMagic));
  EXPECT_EQ(png_size(dir / "snapshots.png"), (std::pair<int, int>{8 * 220, 360}));

  expect_page_self_contained(dir);
  const std::string html = slurp(dir / "report.html");
  for (const char* text : {"hip_l", "ankle_r", "foot_l", "animation.mp4", "snapshots.png",
                           "figures/joint_hip_l.png", "figures/contact_foot_l.svg"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
  // The stand is no walk: no comparison with the paper's walking figures.
  EXPECT_EQ(html.find("paper's figures beside ours"), std::string::npos);
}

TEST(Report, ReportCommandRebuildsFromTheFolderAloneAndChromiumRendersIt) {
  const fs::path work = temp_dir("rebuild");
  const fs::path first = work / "first";
  Outcome o = bipedsim("run '" + kStand + "' --out '" + first.string() +
                           "' --set duration_s=0.5 --no-report",
                       work);
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_FALSE(fs::exists(first / "report.html"));
  EXPECT_FALSE(fs::exists(first / "figures"));
  // The folder moved elsewhere still makes its report: it holds the model.
  const fs::path dir = work / "moved";
  fs::rename(first, dir);
  o = bipedsim("report '" + dir.string() + "' --video-size 240x136 --fps 10 --slowmo 2", work);
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_EQ(video_frames(dir / "animation.mp4", work), animation_frame_count(0.5, 10.0, 2.0));
  EXPECT_EQ(animation_frame_count(0.5, 10.0, 2.0), 11);
  expect_page_self_contained(dir);
  EXPECT_NE(slurp(dir / "report.html").find("Slow motion"), std::string::npos);

  // Headless Chromium renders the page to a screenshot that is not blank.
  ASSERT_TRUE(find_on_path("chromium").has_value())
      << "chromium is not installed: run scripts/install_deps.sh (Debian package chromium)";
  const fs::path shot = work / "screenshot.png";
  o = shell("timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
            "--no-first-run --user-data-dir='" + (work / "chromium-profile").string() +
                "' --window-size=1100,1600 --screenshot='" + shot.string() + "' 'file://" +
                (dir / "report.html").string() + "'",
            work);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  ASSERT_TRUE(starts_with_bytes(shot, kPngMagic)) << o.err;
  cairo_surface_t* image = cairo_image_surface_create_from_png(shot.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  long dark = 0, coloured = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x;
      const int b = p[0], g = p[1], r = p[2];
      if (r + g + b < 3 * 160) ++dark;                                 // text, lines
      if (std::max({r, g, b}) - std::min({r, g, b}) > 60) ++coloured;  // pictures, curves
      if (colours.size() < 1000) colours.insert((r << 16) | (g << 8) | b);
    }
  cairo_surface_destroy(image);
  EXPECT_GE(w, 1000);
  EXPECT_GT(dark, static_cast<long>(w) * h / 1000) << "the screenshot is blank";
  EXPECT_GT(coloured, static_cast<long>(w) * h / 1000) << "no pictures in the screenshot";
  EXPECT_GT(colours.size(), 50u);
}

TEST(Report, PicturesFollowTheLog) {
  const fs::path dir = temp_dir("follow");
  ASSERT_NO_FATAL_FAILURE(simulate_stand(dir, 0.3));
  const Model model = load_model((dir / "model.yaml").string());
  CsvTable log = read_csv_table(dir / "log.csv");
  const std::vector<FigureSpec> figures = standard_figures(model, log.columns);
  write_figures(dir, figures, log);
  const std::string hip_before = slurp(dir / "figures" / "joint_hip_l.svg");
  const std::string com_before = slurp(dir / "figures" / "com_cop.svg");

  // Change the left hip's torque in the log (a 50 N*m offset) and draw again.
  for (double& v : log.values[static_cast<std::size_t>(log.column_index("hip_l_torque_Nm"))]) v += 50.0;
  write_csv_table(dir / "log.csv", log);
  write_figures(dir, figures, read_csv_table(dir / "log.csv"));
  EXPECT_NE(slurp(dir / "figures" / "joint_hip_l.svg"), hip_before) << "the hip plot ignored the log";
  EXPECT_EQ(slurp(dir / "figures" / "com_cop.svg"), com_before) << "a plot changed without its data";
}

TEST(Report, PlotZoomsIntoARangeAtFullResolution) {
  // --from/--to keep the log's rows in [from, to] (the decimation then works on those alone, so
  // a zoom into a long log keeps its samples; here the 0.2 s stand's 26 rows in 0.05-0.1 s are
  // all kept), and set the x axis; --ylim sets the y axis. Ranges that are empty or hold no row
  // are refused, exit 2.
  const fs::path dir = temp_dir("plot_range");
  ASSERT_NO_FATAL_FAILURE(simulate_stand(dir, 0.2));
  const std::string log = (dir / "log.csv").string();
  const std::string out = (dir / "zoom.svg").string();
  Outcome o = bipedsim("plot '" + log + "' ankle_r_torque_Nm --from 0.05 --to 0.1 --ylim -10,20 -o '" +
                           out + "'",
                       dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const CsvTable full = read_csv_table(dir / "log.csv");
  const CsvTable zoom = read_csv_table(dir / "zoom.csv");
  std::size_t within = 0;
  for (double t : full.column("time_s")) within += t >= 0.05 && t <= 0.1 ? 1 : 0;
  EXPECT_EQ(zoom.rows(), within);
  EXPECT_GE(within, 20u);
  for (double t : zoom.column("time_s")) {
    EXPECT_GE(t, 0.05);
    EXPECT_LE(t, 0.1);
  }
  const std::string script = slurp(dir / "zoom.gp");
  EXPECT_NE(script.find("set xrange [0.05:0.1]"), std::string::npos) << script;
  EXPECT_NE(script.find("set yrange [-10:20]"), std::string::npos) << script;
  EXPECT_EQ(xml_problem(slurp(dir / "zoom.svg")), "");
  o = bipedsim("plot '" + log + "' ankle_r_torque_Nm --to 0.1 -o '" + out + "'", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(slurp(dir / "zoom.gp").find("set xrange [*:0.1]"), std::string::npos);
  for (const char* bad : {"--from 0.1 --to 0.05", "--ylim 5", "--ylim 20,-10", "--from 7"}) {
    o = bipedsim("plot '" + log + "' ankle_r_torque_Nm " + bad + " -o '" + out + "'", dir);
    EXPECT_EQ(o.exit_code, 2) << bad;
    EXPECT_NE(o.err.find("error:"), std::string::npos) << bad << ": " << o.err;
  }
}

TEST(Report, PlotCommandDrawsNamedColumnsAsSvgOrPng) {
  const fs::path dir = temp_dir("plot");
  ASSERT_NO_FATAL_FAILURE(simulate_stand(dir, 0.2));
  const std::string log = (dir / "log.csv").string();
  Outcome o = bipedsim("plot '" + log + "' hip_l_torque_Nm ankle_r_torque_Nm -o '" +
                   (dir / "torques.svg").string() + "'",
               dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string svg = slurp(dir / "torques.svg");
  EXPECT_EQ(xml_problem(svg), "");
  for (const char* text : {"hip_l_torque_Nm", "ankle_r_torque_Nm", "value (N·m)", "time (s)"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "torques.gp"));
  EXPECT_EQ(read_csv_table(dir / "torques.csv").columns,
            (std::vector<std::string>{"time_s", "hip_l_torque_Nm", "ankle_r_torque_Nm"}));
  // Its data would overwrite the log: refused, the log untouched.
  const std::string log_text = slurp(log);
  o = bipedsim("plot '" + log + "' com_z_m -o '" + (dir / "log.svg").string() + "'", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("the log itself"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(log), log_text);
  o = bipedsim("plot '" + log + "' com_z_m --x com_x_m -o '" + (dir / "path.png").string() + "'", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(starts_with_bytes(dir / "path.png", kPngMagic));

  o = bipedsim("plot '" + log + "' elbow_torque_Nm -o '" + (dir / "x.png").string() + "'", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("no column 'elbow_torque_Nm'"), std::string::npos) << o.err;
  o = bipedsim("plot '" + log + "' com_z_m -o '" + (dir / "x.pdf").string() + "'", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find(".png or .svg"), std::string::npos) << o.err;
}

TEST(Report, MissingProgramsAreNamedWithTheirPackage) {
  const fs::path dir = temp_dir("missing");
  ASSERT_NO_FATAL_FAILURE(simulate_stand(dir, 0.1));
  // No gnuplot or ffmpeg on PATH: exit 4 and a message saying what to install.
  const Outcome o = shell("PATH=/nonexistent '" + std::string(BIPEDSIM_EXECUTABLE) + "' report '" +
                dir.string() + "'",
            dir);
  EXPECT_EQ(o.exit_code, 4) << o.out << o.err;
  EXPECT_NE(o.err.find("'gnuplot' was not found"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("apt-get install gnuplot-nox"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--no-report"), std::string::npos) << o.err;
}

TEST(Report, AnFfmpegWithoutLibzimgMakesTheGifWithSwscale) {
  const fs::path dir = temp_dir("nozimg");
  ASSERT_NO_FATAL_FAILURE(simulate_stand(dir, 0.3));
  const auto ffmpeg = find_on_path("ffmpeg");
  ASSERT_TRUE(ffmpeg.has_value());
  // An ffmpeg that knows no zscale filter, as one built without libzimg says.
  fs::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "ffmpeg")
      << "#!/bin/sh\necho \"$*\" >>'" << (dir / "calls.txt").string() << "'\n"
      << "case \"$*\" in *zscale*) echo \"No such filter: 'zscale'\" >&2; exit 1;; esac\n"
      << "exec '" << ffmpeg->string() << "' \"$@\"\n";
  fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
  const Outcome o = shell("PATH='" + (dir / "bin").string() + "':\"$PATH\" '" +
                              std::string(BIPEDSIM_EXECUTABLE) + "' report '" + dir.string() +
                              "' --video-size 240x136 --fps 10",
                          dir);
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_EQ(video_frames(dir / "animation.mp4", dir), animation_frame_count(0.3, 10.0, 1.0));
  ASSERT_TRUE(starts_with_bytes(dir / "animation.gif", "GIF89a"));
  EXPECT_GT(video_frames(dir / "animation.gif", dir), 2);
  EXPECT_FALSE(fs::exists(dir / "animation.ffmpeg.log"));
  // Asked with zscale first, then again with swscale's lanczos.
  std::istringstream calls(slurp(dir / "calls.txt"));
  std::string first, second, more;
  std::getline(calls, first);
  std::getline(calls, second);
  EXPECT_NE(first.find("zscale"), std::string::npos) << first;
  EXPECT_NE(second.find("scale=240:-2:flags=lanczos"), std::string::npos) << second;
  EXPECT_FALSE(std::getline(calls, more)) << more;
}

TEST(Report, PageComparesAWalkWithThePaper) {
  Json summary = {{"scenario", "paper_walk"}, {"completed", true}, {"fell", false}};
  summary["walk"] = {{"steps", 4},
                     {"distance_m", 1.2},
                     {"mean_speed_mps", 0.4},
                     {"fell", false},
                     {"first_step",
                      {{"ankle_r_peak_torque_Nm", 75.5},
                       {"hip_l_torque_min_Nm", -33.0},
                       {"hip_l_torque_max_Nm", 28.0}}}};
  const std::string html = report_html(summary, {});
  EXPECT_EQ(xml_problem(html.substr(html.find("<html"))), "");
  for (const char* text : {"paper's figures beside ours", "80 N&middot;m", "75.5", "+30 to -35",
                           "-33", "+28", "<td>4</td>", "1.2 m"})
    EXPECT_NE(html.find(text), std::string::npos) << text << "\n" << html;
  // A run's message is text, not markup, on the page.
  summary["completed"] = false;
  summary["message"] = "a<b & \"c\">'d'";
  const std::string stopped = report_html(summary, {});
  EXPECT_NE(stopped.find("a&lt;b &amp; &quot;c&quot;&gt;&apos;d&apos;"), std::string::npos) << stopped;
}

// --------------------------------------------------------------------------------------------

// Pixels of `surface` within 12 levels per channel of colour (r, g, b) in 0..1.
int pixels_near(cairo_surface_t* surface, double r, double g, double b) {
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  int count = 0;
  for (int y = 0; y < cairo_image_surface_get_height(surface); ++y)
    for (int x = 0; x < cairo_image_surface_get_width(surface); ++x) {
      const unsigned char* px = data + y * stride + 4 * x;  // ARGB32, native endian: B, G, R, A
      if (std::abs(px[2] - 255 * r) <= 12 && std::abs(px[1] - 255 * g) <= 12 &&
          std::abs(px[0] - 255 * b) <= 12)
        ++count;
    }
  return count;
}

TEST(Drawing, TwoLegsGetTwoColoursWhateverTheyAreCalled) {
  // issue 22, part 7: legs named front_*/back_* (no _l/_r) are the two chains below the pelvis
  // that end in contact points: the first is drawn light blue, the second dark blue, the
  // pelvis and torso grey (robot_drawing.cpp's fill colours).
  ModelBuilder m("other_names");
  const Shape bone{Shape::Kind::segment, {0.0, 0.0}, {0.0, -0.4}, {}, {}, 0.03};
  m.body("pelvis", 6.0, {0.0, 0.0}, 0.01, bone).body("torso", 8.0, {0.0, 0.2}, 0.1, bone);
  for (const std::string s : {"front", "back"}) {
    m.body(s + "_thigh", 4.0, {0.0, -0.2}, 0.05, bone).body(s + "_shin", 3.0, {0.0, -0.2}, 0.04, bone);
    m.point(s + "_sole", s + "_shin", {0.0, -0.4});
  }
  m.planar("base", "world", "pelvis").weld("spine", "pelvis", "torso", {0.0, 0.0});
  for (const std::string s : {"front", "back"})
    m.revolute(s + "_hip", "pelvis", s + "_thigh", {0.0, 0.0})
        .revolute(s + "_knee", s + "_thigh", s + "_shin", {0.0, -0.4});
  const Model model = m.build();
  RobotPose pose;
  pose.q = VecX::Zero(model.nq());
  pose.q[1] = 0.8;
  pose.q[model.joint_coordinate("front_hip")] = 0.4;   // the legs apart, so both show
  pose.q[model.joint_coordinate("back_hip")] = -0.4;
  pose.point_force_N.assign(model.spec().points.size(), Vec2::Zero());
  pose.point_in_contact.assign(model.spec().points.size(), false);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 400, 300);
  cairo_t* cr = cairo_create(surface);
  DynamicsData data(model);
  draw_scene(cr, model, data, pose, fit_view(0.0, 400, 300, model_height_m(model)), 400, 300,
             1e-3, {});
  const int light = pixels_near(surface, 0.62, 0.76, 0.93), dark = pixels_near(surface, 0.17, 0.38, 0.72),
            grey = pixels_near(surface, 0.62, 0.62, 0.64);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  EXPECT_GT(light, 100);
  EXPECT_GT(dark, 100);
  EXPECT_GT(grey, 50);  // the pelvis and torso
}

TEST(Csv, ReadsBackWhatTheWriterWroteAndNamesTheBadLine) {
  const fs::path dir = temp_dir("csv");
  {
    CsvWriter w(dir / "t.csv");
    w.header({"time_s", "a", "b"});
    w.row(std::vector<double>{0.0, 0.1, NAN});
    w.row(std::vector<double>{0.5, -1e-300, 3.0});
    w.commit();
  }
  const CsvTable t = read_csv_table(dir / "t.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"time_s", "a", "b"}));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("a")[0], 0.1);
  EXPECT_EQ(t.column("a")[1], -1e-300);
  EXPECT_TRUE(std::isnan(t.column("b")[0]));
  EXPECT_EQ(t.column_index("c"), -1);
  EXPECT_EQ(read_csv_header(dir / "t.csv"), t.columns);
  std::ofstream(dir / "bad.csv") << "time_s,a\n0,1\n0.1,x\n";
  try {
    read_csv_table(dir / "bad.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3:"), std::string::npos) << e.what();
  }
}

TEST(Csv, BackgroundRowsWriteTheSameBytesInOrderAndKeepAHalfRunPartial) {
  // 1,000 rows cross three of its 256-row blocks and end inside a fourth: a CsvWriter fed by the
  // thread writes the file the caller's CsvWriter does, byte for byte (the rows in order). A
  // half run: without finish() and commit() every row given is written, under the partial name.
  const fs::path dir = temp_dir("background_rows");
  const std::vector<std::string> header{"time_s", "a", "b"};
  {
    CsvWriter plain(dir / "plain.csv");
    CsvWriter fed(dir / "background.csv");
    fed.header(header);
    BackgroundRows background(header.size(), [&](std::span<const double> r) { fed.row(r); });
    plain.header(header);
    for (int r = 0; r < 1000; ++r) {
      const std::vector<double> row{r * 1e-3, std::sin(r * 0.1) * 1e5, r % 7 ? 1.0 / r : NAN};
      plain.row(row);
      background.row(row);
    }
    EXPECT_THROW(background.row(std::vector<double>{1.0}), std::invalid_argument);
    plain.commit();
    background.finish();
    fed.commit();
  }
  EXPECT_EQ(slurp(dir / "background.csv"), slurp(dir / "plain.csv"));
  EXPECT_EQ(read_csv_table(dir / "background.csv").rows(), 1000u);
  {
    CsvWriter fed(dir / "unfinished.csv");
    fed.header(header);
    BackgroundRows unfinished(header.size(), [&](std::span<const double> r) { fed.row(r); });
    for (int r = 0; r < 300; ++r) unfinished.row(std::vector<double>{r * 1.0, 0.0, 0.0});
  }
  EXPECT_FALSE(fs::exists(dir / "unfinished.csv"));
  ASSERT_TRUE(fs::exists(dir / "unfinished.csv.partial"));
  fs::rename(dir / "unfinished.csv.partial", dir / "unfinished.csv");
  EXPECT_EQ(read_csv_table(dir / "unfinished.csv").rows(), 300u);  // every row it was given
  EXPECT_THROW(BackgroundRows(0, [](std::span<const double>) {}), std::invalid_argument);
}

TEST(Csv, BackgroundRowsHandTheConsumersErrorToTheCaller) {
  // The consumer fails at row 600 (inside the third block): it sees no row after that one, and
  // the caller gets the error from a later row() or from finish(), not a lost one.
  int seen = 0;
  BackgroundRows rows(1, [&](std::span<const double> r) {
    ++seen;
    if (r[0] == 600.0) throw std::runtime_error("disk full at row 600");
  });
  try {
    for (int r = 0; r < 5000; ++r) rows.row(std::vector<double>{static_cast<double>(r)});
    rows.finish();
    FAIL() << "expected the consumer's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full at row 600");
  }
  EXPECT_EQ(seen, 601);
}

TEST(Progress, LineShowsFractionElapsedAndRemainingTime) {
  EXPECT_EQ(progress_line("run", 0.5, 10.0, 10), "run [#####.....]  50%  elapsed 0:10  left 0:10");
  EXPECT_EQ(progress_line("run", 0.0, 1.0, 4), "run [....]   0%  elapsed 0:01  left --:--");
  EXPECT_EQ(progress_line("run", 1.0, 75.0, 4), "run [####] 100%  elapsed 1:15  left 0:00");
  EXPECT_EQ(format_duration(3725), "1:02:05");
  // Drawn to a file when enabled; nothing at all when disabled.
  std::FILE* file = std::tmpfile();
  {
    ProgressBar bar("work", true, file);
    bar.update(0.25);
    bar.finish();
  }
  std::rewind(file);
  char buffer[512] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, file);
  const std::string drawn(buffer, n);
  EXPECT_NE(drawn.find("work ["), std::string::npos) << drawn;
  EXPECT_NE(drawn.find("100%"), std::string::npos) << drawn;
  EXPECT_EQ(drawn.back(), '\n');
  std::fclose(file);
  std::FILE* quiet = std::tmpfile();
  {
    ProgressBar bar("work", false, quiet);
    bar.update(0.5);
  }
  EXPECT_EQ(std::ftell(quiet), 0L);
  std::fclose(quiet);
  EXPECT_FALSE(progress_wanted(true));
}

TEST(Progress, RunProgressReadsTheLastLoggedTime) {
  const fs::path dir = temp_dir("tail");
  std::ofstream(dir / "log.csv.partial") << "time_s,a\n0,1\n0.25,2\n0.5,3\n0.7";  // last line partial
  EXPECT_EQ(last_logged_time_s(dir / "log.csv.partial"), 0.5);
  std::ofstream(dir / "header.csv") << "time_s,a\n";
  EXPECT_TRUE(std::isnan(last_logged_time_s(dir / "header.csv")));
  EXPECT_TRUE(std::isnan(last_logged_time_s(dir / "none.csv")));
}

TEST(Figures, ColumnUnitsComeFromTheirNames) {
  EXPECT_EQ(column_unit("hip_l_torque_Nm"), "N·m");
  EXPECT_EQ(column_unit("heel_l_fz_N"), "N");
  EXPECT_EQ(column_unit("com_x_m"), "m");
  EXPECT_EQ(column_unit("hip_l_desired_rad"), "rad");
  EXPECT_EQ(column_unit("foot_l_contact"), "0/1");
  EXPECT_EQ(column_unit("hip_l"), "");
}

}  // namespace
