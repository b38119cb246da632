#pragma once
// The one error type for bad input (scenario, URDF, mesh, command line): it names where the
// problem is so that the message can point the user at it.
#include <stdexcept>
#include <string>
#include <vector>

namespace crossbench::robot {

struct InputProblem {
  std::string file;  // path, or "--set" for a command-line override
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
  std::string key;   // dotted key path or element name, may be empty
  std::string message;

  // "file:line:column: key: message", leaving out what is unknown.
  std::string to_string() const;
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(InputProblem problem);
  explicit InputError(std::vector<InputProblem> problems);
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

}  // namespace crossbench::robot
