#include "task/ground_task.hpp"

#include <cmath>
#include <cstdio>

namespace asymov::task {

double NumExpr::eval(const double* values) const {
  double stack[kMaxStack];
  int sp = 0;
  for (const Instr& in : code) {
    switch (in.op) {
      case Op::Const:
        stack[sp++] = in.value;
        break;
      case Op::Var:
        stack[sp++] = values[in.var];
        break;
      case Op::Neg:
        stack[sp - 1] = -stack[sp - 1];
        break;
      case Op::Add:
        --sp;
        stack[sp - 1] += stack[sp];
        break;
      case Op::Sub:
        --sp;
        stack[sp - 1] -= stack[sp];
        break;
      case Op::Mul:
        --sp;
        stack[sp - 1] *= stack[sp];
        break;
      case Op::Div:
        --sp;
        stack[sp - 1] = stack[sp] == 0 ? std::nan("") : stack[sp - 1] / stack[sp];
        break;
    }
  }
  return sp == 1 ? stack[0] : std::nan("");
}

void NumExpr::collect_vars(std::vector<int>& out) const {
  for (const Instr& in : code) {
    if (in.op == Op::Var) out.push_back(in.var);
  }
}

std::string NumExpr::str(const std::vector<std::string>& var_names) const {
  std::vector<std::string> st;
  for (const Instr& in : code) {
    switch (in.op) {
      case Op::Const: {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", in.value);
        st.emplace_back(buf);
        break;
      }
      case Op::Var:
        st.push_back(var_names[in.var]);
        break;
      case Op::Neg:
        st.back() = "(- " + st.back() + ")";
        break;
      default: {
        std::string b = st.back();
        st.pop_back();
        const char* sym = in.op == Op::Add   ? "+"
                          : in.op == Op::Sub ? "-"
                          : in.op == Op::Mul ? "*"
                                             : "/";
        st.back() = std::string("(") + sym + " " + st.back() + " " + b + ")";
      }
    }
  }
  return st.empty() ? "?" : st.back();
}

bool NumCondition::holds(const double* values) const {
  const double a = lhs.eval(values), b = rhs.eval(values);
  switch (cmp) {
    case pddl::CompareOp::Lt:
      return a < b;
    case pddl::CompareOp::Le:
      return a <= b;
    case pddl::CompareOp::Eq:
      return a == b;
    case pddl::CompareOp::Ge:
      return a >= b;
    case pddl::CompareOp::Gt:
      return a > b;
  }
  return false;
}

std::string NumCondition::str(const std::vector<std::string>& var_names) const {
  const char* sym = cmp == pddl::CompareOp::Lt   ? "<"
                    : cmp == pddl::CompareOp::Le ? "<="
                    : cmp == pddl::CompareOp::Eq ? "="
                    : cmp == pddl::CompareOp::Ge ? ">="
                                                 : ">";
  return std::string("(") + sym + " " + lhs.str(var_names) + " " + rhs.str(var_names) + ")";
}

}  // namespace asymov::task
