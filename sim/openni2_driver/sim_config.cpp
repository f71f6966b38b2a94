#include "sim_config.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace halfdr::sim::openni2_driver {

namespace {

using Problems = std::vector<std::string>;

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

// OpenNI2 loads drivers from another working directory than the process's: a relative path
// is taken relative to the shell's ($PWD), where the user typed it.
std::string FromUser(const std::string& path) {
  if (path.empty() || path.front() == '/') return path;
  const std::string pwd = Env("PWD");
  return pwd.empty() ? path : pwd + "/" + path;
}

void ParseFrames(const std::string& frames, Config* c, Problems* problems) {
  if (std::sscanf(frames.c_str(), "%d:%d", &c->begin, &c->end) != 2 || c->begin < 0 || c->end <= c->begin) {
    problems->push_back("HALFDR_SIM_FRAMES=\"" + frames + "\": expected A:B with 0 <= A < B");
  }
}

void ParseFps(const std::string& fps, Config* c, Problems* problems) {
  char* rest = nullptr;
  c->fps = std::strtod(fps.c_str(), &rest);
  if (*rest != '\0' || !(c->fps > 0 && c->fps <= 1000)) {
    problems->push_back("HALFDR_SIM_FPS=\"" + fps + "\": expected frames per second in (0, 1000]");
  }
}

void ParseSensors(const std::string& sensors, Config* c, Problems* problems) {
  c->present = {false, false, false};
  std::stringstream list(sensors);
  for (std::string name; std::getline(list, name, ',');) {
    if (const auto role = ParseCameraRole(name)) {
      c->present[*role] = true;
    } else {
      problems->push_back("HALFDR_SIM_SENSORS=\"" + sensors + "\": \"" + name + "\" is not left, center or right");
    }
  }
}

void ParseUnplug(const std::string& unplug, Config* c, Problems* problems) {
  const std::size_t at = unplug.find('@');
  const auto role = at == std::string::npos ? std::nullopt : ParseCameraRole(unplug.substr(0, at));
  if (!role || std::sscanf(unplug.c_str() + at + 1, "%d", &c->unplug_frame) != 1) {
    problems->push_back("HALFDR_SIM_UNPLUG=\"" + unplug + "\": expected ROLE@FRAME, e.g. right@40");
  }
  c->unplug_role = role;
}

void ParseClockOffsets(const std::string& offsets, Config* c, Problems* problems) {
  std::stringstream list(offsets);
  for (std::string item; std::getline(list, item, ',');) {
    const std::size_t eq = item.find('=');
    const auto role = eq == std::string::npos ? std::nullopt : ParseCameraRole(item.substr(0, eq));
    double ms = 0;
    if (!role || std::sscanf(item.c_str() + eq + 1, "%lf", &ms) != 1) {
      problems->push_back("HALFDR_SIM_CLOCK_OFFSET_MS=\"" + offsets + "\": expected ROLE=MS[,ROLE=MS]");
      continue;
    }
    c->clock_offset_us[*role] = std::llround(ms * 1000);
  }
}

}  // namespace

void Complain(const std::string& message) { std::fprintf(stderr, "halfdr-sim OpenNI2 driver: %s\n", message.c_str()); }

std::optional<Config> Config::FromEnvironment() {
  Config c;
  c.scene = FromUser(Env("HALFDR_SIM_SCENE"));
  c.dataset = FromUser(Env("HALFDR_SIM_DATASET"));
  if (c.scene.empty() && c.dataset.empty()) return std::nullopt;
  Problems problems;
  if (!c.scene.empty() && !c.dataset.empty()) problems.push_back("HALFDR_SIM_SCENE and HALFDR_SIM_DATASET: set one");
  const struct {
    const char* name;
    void (*parse)(const std::string&, Config*, Problems*);
  } variables[] = {{"HALFDR_SIM_FRAMES", ParseFrames},
                   {"HALFDR_SIM_FPS", ParseFps},
                   {"HALFDR_SIM_SENSORS", ParseSensors},
                   {"HALFDR_SIM_UNPLUG", ParseUnplug},
                   {"HALFDR_SIM_CLOCK_OFFSET_MS", ParseClockOffsets}};
  for (const auto& variable : variables) {
    if (const std::string value = Env(variable.name); !value.empty()) variable.parse(value, &c, &problems);
  }
  for (const std::string& problem : problems) Complain(problem);
  if (!problems.empty()) return std::nullopt;
  return c;
}

}  // namespace halfdr::sim::openni2_driver
