// prepared_form (prepared_form.hpp).
#include "emit/prepared_form.hpp"

namespace mechgen {

std::optional<Program> mode_determinant_program(const CompiledModel& compiled) {
  for (const CompiledModelKernel& k : compiled.kernels)
    if (k.kernel.id == KernelId::singularity) {
      // the program prints only the nodes its outputs need (Program::schedule): the same
      // arithmetic as the kernel's first output, without the rest
      Program det = k.programs.body;
      det.outputs.resize(1);
      return det;
    }
  return std::nullopt;
}

PreparedForm prepared_form(const CompiledModel& compiled, const CompiledModelKernel& kernel) {
  const CompiledKernel& programs = kernel.programs;
  std::vector<std::pair<std::string, const Program*>> order;
  std::optional<Program> mode;
  if (!kernel.kernel.newton) {
    order = {{"body", &programs.body}};
  } else if (programs.closed_form) {
    order = {{"initial_guess", &programs.guess}, {"finish", &programs.body}};
  } else {
    order = {{"initial_guess", &programs.guess}, {"converge", &programs.step}, {"finish", &programs.body}};
    mode = mode_determinant_program(compiled);
    if (mode) order.push_back({"mode_determinant", &*mode});
  }
  PreparedForm form;
  for (const auto& [function, program] : order) {
    PreparedForm::Part part{function, split_at_parameters(*program, "prepared", form.size), form.size};
    form.size += static_cast<int>(part.split.prepare.outputs.size());
    form.parts.push_back(std::move(part));
  }
  return form;
}

std::string prepared_type(const std::string& kernel_name) {
  std::string type;
  bool upper_next = true;
  for (char c : kernel_name) {
    if (c == '_') {
      upper_next = true;
      continue;
    }
    type += upper_next && c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
    upper_next = false;
  }
  return type + "Prepared";
}

}  // namespace mechgen
