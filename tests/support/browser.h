// Test support: opening a viewer page (view/viewer.h) in headless Chromium, reading what the page
// says it drew, and looking at a screenshot.
#pragma once

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include <nlohmann/json.hpp>

#include "run.h"

namespace ompl_ddp::testing {

// Headless Chromium with WebGL on SwiftShader (no GPU here); its own profile per call. The DOM
// is dumped after the load event (the page draws its first frame before it); the screenshot
// waits for a few seconds of the page's own (virtual) time.
inline std::string chromium(const TempDir& dir, const std::string& page, const std::string& what) {
  const bool shot = what.rfind("--screenshot", 0) == 0;
  return "chromium --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --use-angle=swiftshader"
         " --user-data-dir=" + dir.file(shot ? "profile-shot" : "profile-dom") + " --window-size=1200,800" +
         (shot ? " --virtual-time-budget=4000" : "") + " --enable-logging=stderr --v=0 " + what + " file://" + page;
}

struct Opened {
  nlohmann::json ready;  // the page's data-ready attribute
  std::string errors;    // its data-errors attribute, "" when none
  std::string console;   // console lines Chromium logged
};

inline Opened openPage(const TempDir& dir, const std::string& page) {
  const auto r = runCommand(chromium(dir, page, "--dump-dom") + " 2> " + dir.file("console.txt"));
  EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 500);
  Opened o;
  std::smatch m;
  if (std::regex_search(r.output, m, std::regex("data-ready=\"([^\"]*)\""))) {
    o.ready = nlohmann::json::parse(std::regex_replace(m[1].str(), std::regex("&quot;"), "\""));
  }
  if (std::regex_search(r.output, m, std::regex("data-errors=\"([^\"]*)\""))) o.errors = m[1].str();
  std::ifstream console(dir.file("console.txt"));
  for (std::string line; std::getline(console, line);) {
    if (line.find("CONSOLE") != std::string::npos && line.find("GL Driver Message") == std::string::npos) o.console += line + "\n";
  }
  return o;
}

// Share of non-background pixels in the middle fifth of a PNG screenshot.
inline double centreInk(const std::string& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, png.c_str())) return -1;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) return -1;
  int ink = 0, all = 0;
  for (unsigned y = image.height * 2 / 5; y < image.height * 3 / 5; ++y) {
    for (unsigned x = image.width * 2 / 5; x < image.width * 3 / 5; ++x) {
      const unsigned char* p = &rgb[3 * (y * image.width + x)];
      ++all;
      ink += std::abs(p[0] - 0xf4) + std::abs(p[1] - 0xf6) + std::abs(p[2] - 0xf9) > 24;
    }
  }
  return static_cast<double>(ink) / all;
}

}  // namespace ompl_ddp::testing
