#include "fitconnect/fitconnect.h"

namespace fitconnect {

std::string to_string(Method method) {
  switch (method) {
    case Method::fitconnect: return "fitconnect";
    case Method::hnn_crust: return "hnn-crust";
  }
  return "unknown";
}

std::string to_string(SampleClass kind) {
  switch (kind) {
    case SampleClass::curve: return "curve";
    case SampleClass::terminus: return "terminus";
    case SampleClass::corner: return "corner";
    case SampleClass::removed: return "removed";
  }
  return "unknown";
}

Method parse_method(const std::string& text) {
  if (text == "fitconnect") return Method::fitconnect;
  if (text == "hnn-crust" || text == "hnn_crust") return Method::hnn_crust;
  throw InvalidInput("unknown method '" + text + "' (expected fitconnect or hnn-crust)");
}

std::string to_string(Schedule schedule) {
  switch (schedule) {
    case Schedule::tiled: return "tiled";
    case Schedule::reference: return "reference";
  }
  return "unknown";
}

Schedule parse_schedule(const std::string& text) {
  if (text == "tiled") return Schedule::tiled;
  if (text == "reference") return Schedule::reference;
  throw InvalidInput("unknown schedule '" + text + "' (expected tiled or reference)");
}

std::string version() { return FITCONNECT_VERSION; }

}  // namespace fitconnect
