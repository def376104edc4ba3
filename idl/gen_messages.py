#!/usr/bin/env python3
"""stride message generator: idl/stride.idl -> plain C++ types and vendor conversions.

One parser, several outputs, so the IDL stays the single source of truth:
  include/stride/msg/messages.hpp      plain C++ types (namespace stride::msg), equality, finite-check,
                                       type traits, JSON printer declarations
  src/messages.cpp                     JSON printer and non-finite field finder
  include/stride/msg/fastdds_convert.hpp   plain <-> fastddsgen classes (::stride::X)
  include/stride/msg/cyclone_convert.hpp   plain <-> idlc C structs (stride_X)
  include/stride/msg/test_pattern.hpp      fillPattern/makePattern: a distinct value in every field

Only the IDL subset stride uses is accepted (one module, @final structs, enums, fixed 1-D arrays,
bounded strings, primitive types); anything else is an error naming the line.

Usage: gen_messages.py IDL OUT_DIR
"""

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

PRIMITIVES = {
    "double": ("double", "float"),
    "float": ("float", "float"),
    "boolean": ("bool", "bool"),
    "octet": ("uint8_t", "int"),
    "char": ("char", "int"),
    "short": ("int16_t", "int"),
    "unsigned short": ("uint16_t", "int"),
    "long": ("int32_t", "int"),
    "unsigned long": ("uint32_t", "int"),
    "long long": ("int64_t", "int"),
    "unsigned long long": ("uint64_t", "int"),
}


@dataclass
class Field:
    name: str
    kind: str  # "prim", "enum", "struct", "string"
    type_name: str  # IDL type name (primitive spelling, enum or struct name)
    bound: int = 0  # string bound
    array: int = 0  # 0: scalar, else fixed length
    comment: str = ""


@dataclass
class Struct:
    name: str
    fields: list = field(default_factory=list)
    comment: str = ""


@dataclass
class Enum:
    name: str
    values: list = field(default_factory=list)


class IdlError(Exception):
    pass


def tokenize(text):
    """Yields (token, line, trailing_comment) with comments removed; trailing // comments are kept
    with the token that ends their line, for documentation of fields."""
    tokens = []
    pending_comment = {}
    lines = text.split("\n")
    clean_lines = []
    in_block = False
    for lineno, line in enumerate(lines, 1):
        out = ""
        i = 0
        while i < len(line):
            if in_block:
                end = line.find("*/", i)
                if end < 0:
                    i = len(line)
                else:
                    in_block = False
                    i = end + 2
            elif line.startswith("/*", i):
                in_block = True
                i += 2
            elif line.startswith("//", i):
                pending_comment[lineno] = line[i + 2 :].strip()
                break
            else:
                out += line[i]
                i += 1
        clean_lines.append(out)
    # lines that hold only a comment, for the doc comment above a declaration
    comment_only = {n for n in pending_comment if not clean_lines[n - 1].strip()}
    token_re = re.compile(r"@?[A-Za-z_][A-Za-z_0-9]*|\d+|::|[{}\[\];,<>()=]|\S")
    for lineno, line in enumerate(clean_lines, 1):
        for m in token_re.finditer(line):
            tokens.append((m.group(0), lineno))
    return tokens, pending_comment, comment_only, clean_lines


class Parser:
    def __init__(self, text, path):
        self.tokens, self.comments, self.comment_only, self.clean_lines = tokenize(text)
        self.pos = 0
        self.path = path
        self.structs = []
        self.enums = []
        self.module = None

    def error(self, msg):
        line = self.tokens[min(self.pos, len(self.tokens) - 1)][1] if self.tokens else 0
        raise IdlError(f"{self.path}:{line}: {msg}")

    def peek(self, k=0):
        if self.pos + k < len(self.tokens):
            return self.tokens[self.pos + k][0]
        return None

    def line(self):
        return self.tokens[self.pos - 1][1]

    def take(self, expected=None):
        if self.pos >= len(self.tokens):
            self.error(f"unexpected end of file, expected {expected!r}")
        tok = self.tokens[self.pos][0]
        if expected is not None and tok != expected:
            self.error(f"expected {expected!r}, got {tok!r}")
        self.pos += 1
        return tok

    def parse(self):
        self.take("module")
        self.module = self.take()
        self.take("{")
        while self.peek() != "}":
            annotations = []
            while self.peek() and self.peek().startswith("@"):
                annotations.append(self.take())
            tok = self.peek()
            if tok == "struct":
                if "@final" not in annotations:
                    self.error("every struct must be @final (Fast DDS 2.9 <-> Cyclone 0.10 interop)")
                self.parse_struct()
            elif tok == "enum":
                self.parse_enum()
            else:
                self.error(f"unsupported declaration {tok!r}")
        self.take("}")
        self.take(";")
        if self.pos != len(self.tokens):
            self.error("only one module is allowed")

    def parse_enum(self):
        self.take("enum")
        e = Enum(self.take())
        self.take("{")
        while True:
            e.values.append(self.take())
            if self.peek() == ",":
                self.take(",")
                continue
            break
        self.take("}")
        self.take(";")
        self.enums.append(e)

    def parse_type(self):
        words = []
        if self.peek() == "unsigned":
            words.append(self.take())
        t = self.take()
        words.append(t)
        if t == "long" and self.peek() == "long":
            words.append(self.take())
        name = " ".join(words)
        if name in PRIMITIVES:
            return ("prim", name, 0)
        if name == "string":
            if self.peek() != "<":
                self.error("unbounded strings are not allowed (a message has one size)")
            self.take("<")
            bound = int(self.take())
            self.take(">")
            return ("string", "string", bound)
        if any(e.name == name for e in self.enums):
            return ("enum", name, 0)
        if any(s.name == name for s in self.structs):
            return ("struct", name, 0)
        self.error(f"unknown type {name!r} (sequences and forward references are not supported)")

    def doc_comment(self, line):
        """The comment-only lines right above line (skipping annotation lines)."""
        n = line - 1
        while n >= 1 and self.clean_lines[n - 1].strip().startswith("@"):
            n -= 1
        doc = []
        while n >= 1 and n in self.comment_only:
            doc.insert(0, self.comments[n])
            n -= 1
        return "\n".join(doc)

    def parse_struct(self):
        self.take("struct")
        s = Struct(self.take())
        s.comment = self.doc_comment(self.line())
        self.take("{")
        while self.peek() != "}":
            kind, type_name, bound = self.parse_type()
            name = self.take()
            array = 0
            if self.peek() == "[":
                self.take("[")
                array = int(self.take())
                self.take("]")
                if self.peek() == "[":
                    self.error("multi-dimensional arrays are not supported")
            self.take(";")
            comment = self.comments.get(self.line(), "")
            s.fields.append(Field(name, kind, type_name, bound, array, comment))
        self.take("}")
        self.take(";")
        self.structs.append(s)


def cpp_type(f):
    if f.kind == "prim":
        base = PRIMITIVES[f.type_name][0]
        if base.endswith("_t"):
            base = "std::" + base
    elif f.kind == "string":
        base = f"BoundedString<{f.bound}>"
    else:
        base = f.type_name
    if f.array:
        return f"std::array<{base}, {f.array}>"
    return base


def is_floating(f):
    return f.kind == "prim" and PRIMITIVES[f.type_name][1] == "float"


def is_topic(s):
    return any(f.name == "header" and f.type_name == "MessageHeader" for f in s.fields)


HEADER_BANNER = "// Generated by idl/gen_messages.py from idl/stride.idl. Do not edit.\n"


def gen_messages_hpp(p):
    o = [HEADER_BANNER, "#pragma once\n"]
    o.append(
        """#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace stride::msg {

// An IDL string<N>: at most N characters, stored inline, so messages never allocate.
template <std::size_t N>
class BoundedString {
 public:
  constexpr BoundedString() = default;
  BoundedString(std::string_view text) { assign(text); }  // NOLINT: implicit, like std::string

  // Copies text; returns false (and keeps the first N characters) when it is longer than N.
  bool assign(std::string_view text) {
    size_ = text.size() < N ? text.size() : N;
    std::memcpy(data_.data(), text.data(), size_);
    data_[size_] = '\\0';
    return text.size() <= N;
  }
  BoundedString& operator=(std::string_view text) {
    assign(text);
    return *this;
  }
  std::string_view view() const { return {data_.data(), size_}; }
  const char* c_str() const { return data_.data(); }
  const char* data() const { return data_.data(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  static constexpr std::size_t capacity() { return N; }

  friend bool operator==(const BoundedString& a, const BoundedString& b) {
    return a.view() == b.view();
  }

 private:
  std::array<char, N + 1> data_{};
  std::size_t size_{0};
};

// Identifies every struct of the IDL; TypeInfo<T> maps a type to it and to its DDS type name.
enum class TypeId : std::uint32_t {
"""
    )
    for s in p.structs:
        o.append(f"  k{s.name},\n")
    o.append("};\n\ntemplate <class T>\nstruct TypeInfo;\n\n")

    for e in p.enums:
        o.append(f"enum class {e.name} : std::uint32_t {{\n")
        for i, v in enumerate(e.values):
            o.append(f"  {v} = {i},\n")
        o.append("};\n")
        o.append(f"inline constexpr std::uint32_t k{e.name}Count = {len(e.values)};\n")
        o.append(f"// The IDL enumerator name, or \"\" for a value outside the enum.\n")
        o.append(f"std::string_view toString({e.name} value);\n\n")

    for s in p.structs:
        for doc_line in s.comment.splitlines():
            o.append(f"// {doc_line}\n".replace("// \n", "//\n"))
        o.append(f"struct {s.name} {{\n")
        for f in s.fields:
            c = f"  // {f.comment}" if f.comment else ""
            o.append(f"  {cpp_type(f)} {f.name}{{}};{c}\n")
        o.append(f"\n  friend bool operator==(const {s.name}&, const {s.name}&) = default;\n")
        o.append("};\n\n")

    for s in p.structs:
        o.append(
            f"template <>\nstruct TypeInfo<{s.name}> {{\n"
            f"  static constexpr TypeId kId = TypeId::k{s.name};\n"
            f'  static constexpr std::string_view kName = "{p.module}::{s.name}";\n'
            f"  static constexpr bool kIsTopicType = {'true' if is_topic(s) else 'false'};\n"
            "};\n\n"
        )

    o.append("// The DDS type name of a TypeId, e.g. \"stride::RobotState\".\n")
    o.append("std::string_view typeName(TypeId id);\n\n")

    o.append("// X(Type) for every struct that carries a MessageHeader, i.e. may be a topic.\n")
    o.append("#define STRIDE_MSG_FOR_EACH_TOPIC_TYPE(X) \\\n")
    topics = [s for s in p.structs if is_topic(s)]
    o.append(" \\\n".join(f"  X({s.name})" for s in topics) + "\n\n")

    # finite checks: inline, allocation-free, used on every write and read
    o.append("// True when every float/double field is finite (no NaN, no inf).\n")
    for s in p.structs:
        o.append(f"bool isFinite(const {s.name}& m);\n")
    o.append("\n")
    o.append("namespace detail {\n")
    o.append("inline bool finite(double x) { return x - x == 0.0; }  // false for NaN and +-inf\n")
    o.append("}  // namespace detail\n\n")
    for s in p.structs:
        o.append(f"inline bool isFinite(const {s.name}& m) {{\n")
        body = []
        for f in s.fields:
            if is_floating(f):
                if f.array:
                    body.append(
                        f"  for (auto x : m.{f.name}) {{\n    if (!detail::finite(x)) return false;\n  }}\n"
                    )
                else:
                    body.append(f"  if (!detail::finite(m.{f.name})) return false;\n")
            elif f.kind == "struct" and struct_has_float(p, f.type_name):
                if f.array:
                    body.append(
                        f"  for (const auto& x : m.{f.name}) {{\n    if (!isFinite(x)) return false;\n  }}\n"
                    )
                else:
                    body.append(f"  if (!isFinite(m.{f.name})) return false;\n")
        if not body:
            o.append("  (void)m;\n")
        o.extend(body)
        o.append("  return true;\n}\n\n")

    o.append(
        "// The path of the first non-finite field, e.g. \"joint_position[3]\"; empty when isFinite(m).\n"
        "// For error messages (allocates); the hot path uses isFinite.\n"
    )
    for s in p.structs:
        o.append(f"std::string nonFiniteField(const {s.name}& m);\n")
    o.append("\n// Appends m as one line of JSON to out (enums as their IDL names).\n")
    for s in p.structs:
        o.append(f"void appendJson(std::string& out, const {s.name}& m);\n")
    o.append("\ntemplate <class T>\nstd::string toJson(const T& m) {\n  std::string out;\n")
    o.append("  appendJson(out, m);\n  return out;\n}\n\n")
    o.append("}  // namespace stride::msg\n")
    return "".join(o)


def struct_has_float(p, name):
    s = next(s for s in p.structs if s.name == name)
    for f in s.fields:
        if is_floating(f):
            return True
        if f.kind == "struct" and struct_has_float(p, f.type_name):
            return True
    return False


def gen_messages_cpp(p):
    o = [HEADER_BANNER]
    o.append(
        r"""#include "stride/msg/messages.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace stride::msg {
namespace {

void appendNumber(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";  // JSON has no NaN or inf; the bus rejects such messages anyway
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}
void appendNumber(std::string& out, float x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}
template <class I>
void appendInteger(std::string& out, I x) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}
void appendBool(std::string& out, bool x) { out += x ? "true" : "false"; }
void appendString(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}
template <class E>
void appendEnum(std::string& out, E e) {
  std::string_view name = toString(e);
  if (name.empty()) {
    appendInteger(out, static_cast<std::uint32_t>(e));
  } else {
    appendString(out, name);
  }
}

}  // namespace

"""
    )
    for e in p.enums:
        o.append(f"std::string_view toString({e.name} value) {{\n  switch (value) {{\n")
        for v in e.values:
            o.append(f'    case {e.name}::{v}: return "{v}";\n')
        o.append('  }\n  return "";\n}\n\n')
    o.append("std::string_view typeName(TypeId id) {\n  switch (id) {\n")
    for s in p.structs:
        o.append(f'    case TypeId::k{s.name}: return "{p.module}::{s.name}";\n')
    o.append('  }\n  return "";\n}\n\n')

    def scalar_json(f, expr):
        if f.kind == "prim":
            kind = PRIMITIVES[f.type_name][1]
            if kind == "float":
                return f"appendNumber(out, {expr});"
            if kind == "bool":
                return f"appendBool(out, {expr});"
            return f"appendInteger(out, {expr});"
        if f.kind == "string":
            return f"appendString(out, {expr}.view());"
        if f.kind == "enum":
            return f"appendEnum(out, {expr});"
        return f"appendJson(out, {expr});"

    for s in p.structs:
        o.append(f"void appendJson(std::string& out, const {s.name}& m) {{\n")
        for i, f in enumerate(s.fields):
            sep = "{" if i == 0 else ","
            o.append(f'  out += "{sep}\\"{f.name}\\":";\n')
            if f.array:
                o.append("  out += '[';\n")
                o.append(f"  for (std::size_t i = 0; i < m.{f.name}.size(); ++i) {{\n")
                o.append("    if (i) out += ',';\n")
                o.append(f"    {scalar_json(f, f'm.{f.name}[i]')}\n  }}\n")
                o.append("  out += ']';\n")
            else:
                o.append(f"  {scalar_json(f, f'm.{f.name}')}\n")
        if not s.fields:
            o.append("  out += '{';\n")
        o.append("  out += '}';\n}\n\n")

    for s in p.structs:
        o.append(f"std::string nonFiniteField(const {s.name}& m) {{\n")
        used = False
        for f in s.fields:
            if is_floating(f):
                used = True
                if f.array:
                    o.append(f"  for (std::size_t i = 0; i < m.{f.name}.size(); ++i) {{\n")
                    o.append(f"    if (!std::isfinite(m.{f.name}[i])) ")
                    o.append(f'return "{f.name}[" + std::to_string(i) + "]";\n  }}\n')
                else:
                    o.append(f'  if (!std::isfinite(m.{f.name})) return "{f.name}";\n')
            elif f.kind == "struct" and struct_has_float(p, f.type_name):
                used = True
                if f.array:
                    o.append(f"  for (std::size_t i = 0; i < m.{f.name}.size(); ++i) {{\n")
                    o.append(f"    std::string inner = nonFiniteField(m.{f.name}[i]);\n")
                    o.append(
                        f'    if (!inner.empty()) return "{f.name}[" + std::to_string(i) + "]." + inner;\n  }}\n'
                    )
                else:
                    o.append(f"  if (std::string inner = nonFiniteField(m.{f.name}); !inner.empty()) ")
                    o.append(f'return "{f.name}." + inner;\n')
        if not used:
            o.append("  (void)m;\n")
        o.append("  return {};\n}\n\n")
    o.append("}  // namespace stride::msg\n")
    return "".join(o)


def gen_fastdds(p):
    """Conversions to and from fastddsgen's classes (accessor style: x.field() returns a reference)."""
    m = p.module
    o = [HEADER_BANNER, "#pragma once\n\n"]
    o.append('#include "fastdds/stride.h"\n#include "fastdds/stridePubSubTypes.h"\n#include "stride/msg/messages.hpp"\n\n')
    o.append("namespace stride::msg::fastdds {\n\n")
    o.append("template <class Plain>\nstruct VendorType;\n\n")
    for s in p.structs:
        o.append(
            f"template <>\nstruct VendorType<{s.name}> {{\n  using Type = ::{m}::{s.name};\n"
            f"  using PubSubType = ::{m}::{s.name}PubSubType;\n}};\n"
        )
    o.append("\n")
    for s in p.structs:
        o.append(f"void toVendor(const {s.name}& src, ::{m}::{s.name}& dst);\n")
        o.append(f"void fromVendor(const ::{m}::{s.name}& src, {s.name}& dst);\n")
    o.append("\n")

    def to_elem(f, s_expr, d_expr):
        if f.kind == "prim":
            return f"{d_expr} = {s_expr};"
        if f.kind == "enum":
            return f"{d_expr} = static_cast<::{m}::{f.type_name}>({s_expr});"
        if f.kind == "string":
            # not fixed_string::assign(data, size): in Fast DDS 2.9 it does not write the
            # terminator, so a shorter string over a longer one in the (reused) writer sample goes
            # out with the old tail ("done" over "written" -> "doneten"); operator=(const char*)
            # copies up to and including the '\\0' (a BoundedString is always terminated)
            return f"{d_expr} = {s_expr}.c_str();"
        return f"toVendor({s_expr}, {d_expr});"

    def from_elem(f, s_expr, d_expr):
        if f.kind == "prim":
            return f"{d_expr} = {s_expr};"
        if f.kind == "enum":
            return f"{d_expr} = static_cast<{f.type_name}>({s_expr});"
        if f.kind == "string":
            return f"{d_expr}.assign(std::string_view({s_expr}.c_str(), {s_expr}.size()));"
        return f"fromVendor({s_expr}, {d_expr});"

    for s in p.structs:
        o.append(f"inline void toVendor(const {s.name}& src, ::{m}::{s.name}& dst) {{\n")
        for f in s.fields:
            if f.array and f.kind == "prim":
                o.append(f"  dst.{f.name}() = src.{f.name};\n")
            elif f.array:
                o.append(f"  for (std::size_t i = 0; i < src.{f.name}.size(); ++i) {{\n")
                o.append(f"    {to_elem(f, f'src.{f.name}[i]', f'dst.{f.name}()[i]')}\n  }}\n")
            else:
                o.append(f"  {to_elem(f, f'src.{f.name}', f'dst.{f.name}()')}\n")
        o.append("}\n\n")
        o.append(f"inline void fromVendor(const ::{m}::{s.name}& src, {s.name}& dst) {{\n")
        for f in s.fields:
            if f.array and f.kind == "prim":
                o.append(f"  dst.{f.name} = src.{f.name}();\n")
            elif f.array:
                o.append(f"  for (std::size_t i = 0; i < dst.{f.name}.size(); ++i) {{\n")
                o.append(f"    {from_elem(f, f'src.{f.name}()[i]', f'dst.{f.name}[i]')}\n  }}\n")
            else:
                o.append(f"  {from_elem(f, f'src.{f.name}()', f'dst.{f.name}')}\n")
        o.append("}\n\n")
    o.append("}  // namespace stride::msg::fastdds\n")
    return "".join(o)


def gen_cyclone(p):
    """Conversions to and from idlc's C structs (stride_X, enumerators stride_NAME, char[N+1])."""
    m = p.module
    o = [HEADER_BANNER, "#pragma once\n\n"]
    o.append('#include <cstring>\n\n#include "stride.h"\n#include "stride/msg/messages.hpp"\n\n')
    o.append("namespace stride::msg::cyclone {\n\n")
    o.append("template <class Plain>\nstruct VendorType;\n\n")
    for s in p.structs:
        o.append(
            f"template <>\nstruct VendorType<{s.name}> {{\n  using Type = ::{m}_{s.name};\n"
            f"  static const dds_topic_descriptor_t* descriptor() {{ return &{m}_{s.name}_desc; }}\n}};\n"
        )
    o.append("\n")
    for s in p.structs:
        o.append(f"void toVendor(const {s.name}& src, ::{m}_{s.name}& dst);\n")
        o.append(f"void fromVendor(const ::{m}_{s.name}& src, {s.name}& dst);\n")
    o.append("\n")

    def to_elem(f, s_expr, d_expr):
        if f.kind == "prim":
            return f"{d_expr} = {s_expr};"
        if f.kind == "enum":
            return f"{d_expr} = static_cast<::{m}_{f.type_name}>({s_expr});"
        if f.kind == "string":
            return (
                f"std::memcpy({d_expr}, {s_expr}.data(), {s_expr}.size());\n"
                f"  {d_expr}[{s_expr}.size()] = '\\0';"
            )
        return f"toVendor({s_expr}, {d_expr});"

    def from_elem(f, s_expr, d_expr):
        if f.kind == "prim":
            return f"{d_expr} = {s_expr};"
        if f.kind == "enum":
            return f"{d_expr} = static_cast<{f.type_name}>({s_expr});"
        if f.kind == "string":
            return f"{d_expr}.assign(std::string_view({s_expr}, strnlen({s_expr}, {f.bound})));"
        return f"fromVendor({s_expr}, {d_expr});"

    for s in p.structs:
        o.append(f"inline void toVendor(const {s.name}& src, ::{m}_{s.name}& dst) {{\n")
        for f in s.fields:
            if f.array:
                o.append(f"  for (std::size_t i = 0; i < {f.array}; ++i) {{\n")
                o.append(f"    {to_elem(f, f'src.{f.name}[i]', f'dst.{f.name}[i]')}\n  }}\n")
            else:
                o.append(f"  {to_elem(f, f'src.{f.name}', f'dst.{f.name}')}\n")
        o.append("}\n\n")
        o.append(f"inline void fromVendor(const ::{m}_{s.name}& src, {s.name}& dst) {{\n")
        for f in s.fields:
            if f.array:
                o.append(f"  for (std::size_t i = 0; i < {f.array}; ++i) {{\n")
                o.append(f"    {from_elem(f, f'src.{f.name}[i]', f'dst.{f.name}[i]')}\n  }}\n")
            else:
                o.append(f"  {from_elem(f, f'src.{f.name}', f'dst.{f.name}')}\n")
        o.append("}\n\n")
    o.append("}  // namespace stride::msg::cyclone\n")
    return "".join(o)


def gen_test_pattern(p):
    """fillPattern(m, seed): a distinct, deterministic value in every field, for round-trip and
    conformance tests (every field of every type must arrive intact)."""
    o = [HEADER_BANNER, "#pragma once\n\n#include <string>\n\n#include \"stride/msg/messages.hpp\"\n\n"]
    o.append("namespace stride::msg {\n\n")
    o.append("// k counts the scalars filled so far, so that every scalar of a message differs.\n")
    for s in p.structs:
        o.append(f"void fillPattern({s.name}& m, std::uint32_t seed, std::uint32_t& k);\n")
    o.append("\n")
    enum_count = {e.name: len(e.values) for e in p.enums}

    def scalar(f, expr):
        if f.kind == "prim":
            kind = PRIMITIVES[f.type_name][1]
            if kind == "float":
                return f"{expr} = static_cast<{PRIMITIVES[f.type_name][0]}>(seed * 1000.0 + k++ + 0.25);"
            if kind == "bool":
                return f"{expr} = ((seed + k++) % 2) == 1;"
            return f"{expr} = static_cast<{cpp_type(Field('', 'prim', f.type_name))}>(seed * 1000u + k++);"
        if f.kind == "enum":
            return f"{expr} = static_cast<{f.type_name}>((seed + k++) % {enum_count[f.type_name]}u);"
        if f.kind == "string":
            # std::string(...) first: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string&&
            return f'{expr}.assign(std::string("s") + std::to_string(seed) + "_" + std::to_string(k++));'
        return f"fillPattern({expr}, seed, k);"

    for s in p.structs:
        o.append(f"inline void fillPattern({s.name}& m, std::uint32_t seed, std::uint32_t& k) {{\n")
        for f in s.fields:
            if f.array:
                o.append(f"  for (auto& x : m.{f.name}) {{\n    {scalar(f, 'x')}\n  }}\n")
            else:
                o.append(f"  {scalar(f, f'm.{f.name}')}\n")
        if not s.fields:
            o.append("  (void)m; (void)seed; (void)k;\n")
        o.append("}\n\n")
    o.append("template <class T>\nT makePattern(std::uint32_t seed) {\n  T m{};\n  std::uint32_t k = 0;\n")
    o.append("  fillPattern(m, seed, k);\n  return m;\n}\n\n")
    o.append("}  // namespace stride::msg\n")
    return "".join(o)


def write_if_changed(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() and path.read_text() == text:
        return
    path.write_text(text)


def main(argv):
    if len(argv) != 3:
        print("usage: gen_messages.py IDL OUT_DIR", file=sys.stderr)
        return 2
    idl, out = Path(argv[1]), Path(argv[2])
    try:
        parser = Parser(idl.read_text(), idl)
        parser.parse()
    except (IdlError, OSError, ValueError) as e:
        print(f"gen_messages.py: error: {e}", file=sys.stderr)
        return 1
    write_if_changed(out / "include/stride/msg/messages.hpp", gen_messages_hpp(parser))
    write_if_changed(out / "src/messages.cpp", gen_messages_cpp(parser))
    write_if_changed(out / "include/stride/msg/fastdds_convert.hpp", gen_fastdds(parser))
    write_if_changed(out / "include/stride/msg/cyclone_convert.hpp", gen_cyclone(parser))
    write_if_changed(out / "include/stride/msg/test_pattern.hpp", gen_test_pattern(parser))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
