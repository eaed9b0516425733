// check_report DIR: the report folder's page opens as one page with everything it names.
// report.md has a title and a result; every file it links or shows is in the folder; every
// PNG it shows carries a legend: in one quadrant of the image, the legend panel's filled box
// (report::legend_panel_colour, at least 3000 pixels), white entry text, and the marks of at
// least two entries in their colours. Prints what it checked; exit status 1 on the first
// failure, with the reason on stderr.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <visp3/io/vpImageIo.h>

#include <vistask/report/overlay.hpp>

namespace fs = std::filesystem;

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "check_report: %s\n", why.c_str());
  return 1;
}

bool is(const vpRGBa& p, const vpColor& c) {
  return p.R == c.R && p.G == c.G && p.B == c.B;
}

// Empty when the image has a legend, else why not.
std::string legend_problem(const vpImage<vpRGBa>& I) {
  const unsigned W = I.getWidth(), H = I.getHeight();
  const vpColor& panel = vistask::report::legend_panel_colour();
  std::string best_problem = "no quadrant holds a legend";
  for (int q = 0; q < 4; ++q) {
    const unsigned u0 = (q % 2) ? W / 2 : 0, v0 = (q / 2) ? H / 2 : 0;
    std::size_t panel_px = 0, white = 0;
    std::map<unsigned, std::size_t> colours;  // RGB -> pixels, neither grey nor panel
    for (unsigned v = v0; v < v0 + H / 2; ++v)
      for (unsigned u = u0; u < u0 + W / 2; ++u) {
        const vpRGBa& p = I[v][u];
        if (is(p, panel)) {
          ++panel_px;
        } else if (p.R == 255 && p.G == 255 && p.B == 255) {
          ++white;
        } else if (!(p.R == p.G && p.G == p.B)) {
          ++colours[(unsigned(p.R) << 16) | (unsigned(p.G) << 8) | p.B];
        }
      }
    if (panel_px < 3000) continue;
    if (white < 100) {
      best_problem = "a panel without white text (" + std::to_string(white) + " white pixels)";
      continue;
    }
    std::size_t marks = 0;
    for (const auto& [rgb, n] : colours) marks += n >= 15;
    if (marks < 2) {
      best_problem = "a panel with " + std::to_string(marks) + " mark colours";
      continue;
    }
    return {};
  }
  return best_problem;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: check_report DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  std::ifstream in(dir / "report.md");
  if (!in) return fail("no " + (dir / "report.md").string());
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (page.rfind("# ", 0) != 0) return fail("report.md does not open with a title");
  if (page.find("**Result:** ") == std::string::npos) return fail("report.md states no result");

  std::set<std::string> named, images;
  const std::regex link(R"((!?)\[[^\]]*\]\(([^)]+)\))");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator();
       ++it) {
    std::string target = (*it)[2];
    for (std::size_t p; (p = target.find("%20")) != std::string::npos;) target.replace(p, 3, " ");
    named.insert(target);
    if ((*it)[1] == "!") images.insert(target);
  }
  if (named.empty()) return fail("report.md names no file");
  for (const std::string& f : named) {
    if (f.find("://") != std::string::npos || f.front() == '/')
      return fail("report.md names '" + f + "', which is not in the folder");
    if (!fs::is_regular_file(dir / f))
      return fail("report.md names '" + f + "', which is not there");
  }
  std::size_t pngs = 0;
  for (const std::string& f : images) {
    if (fs::path(f).extension() != ".png") continue;
    vpImage<vpRGBa> I;
    try {
      vpImageIo::read(I, (dir / f).string());
    } catch (const std::exception& e) {
      return fail("cannot read '" + f + "': " + e.what());
    }
    // The error plot is gnuplot's, with gnuplot's key; the camera images carry our legend.
    if (fs::path(f).stem().string().rfind("error", 0) == 0) continue;
    const std::string problem = legend_problem(I);
    if (!problem.empty()) return fail("'" + f + "' has no legend: " + problem);
    ++pngs;
  }
  if (pngs == 0) return fail("report.md shows no camera image");
  std::printf("check_report: %s: %zu files named, all there; %zu images with a legend\n",
              dir.string().c_str(), named.size(), pngs);
  return 0;
}
