// How the tool reports a failure: one line on standard error and an exit code (commands.h).
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "fitconnect/errors.h"

namespace fitconnect::cli {

int report_exception(std::exception_ptr failure, const std::string& source) {
  // The message names its file where it has one; otherwise `source` is put in front.
  auto named = [&](const std::string& what) {
    return source.empty() || what.starts_with(source) ? what : source + ": " + what;
  };
  try {
    std::rethrow_exception(failure);
  } catch (const InvalidInput& e) {
    std::cerr << "fitconnect: error: " << named(e.what()) << '\n';
  } catch (const IoError& e) {
    std::cerr << "fitconnect: error: " << named(e.what()) << '\n';
  } catch (const LimitExceeded& e) {
    std::cerr << named(e.what()) << '\n';  // the message starts with "fitconnect: stopped ..."
  } catch (const std::exception& e) {
    std::cerr << "fitconnect: internal error: " << named(e.what()) << '\n';
    return kExitInternal;
  } catch (...) {
    std::cerr << "fitconnect: internal error: " << named("an unknown exception") << '\n';
    return kExitInternal;
  }
  return kExitBadInput;
}

}  // namespace fitconnect::cli
