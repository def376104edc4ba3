#!/usr/bin/env python3
"""idl/gen_messages.py refuses IDL that stride's contract forbids, with file:line and the reason,
and generates every output for the real stride.idl."""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

GEN = Path(sys.argv.pop(1)).resolve()  # idl/gen_messages.py
IDL = Path(sys.argv.pop(1)).resolve()  # idl/stride.idl


def run(idl_text):
    with tempfile.TemporaryDirectory() as tmp:
        idl = Path(tmp) / "bad.idl"
        idl.write_text(idl_text)
        return subprocess.run([sys.executable, str(GEN), str(idl), tmp + "/out"],
                              capture_output=True, text=True)


class GeneratorRejects(unittest.TestCase):
    def expect_error(self, text, line, needle):
        r = run(text)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(f"bad.idl:{line}:", r.stderr)
        self.assertIn(needle, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)

    def test_struct_without_final(self):
        self.expect_error("module stride {\n  struct A { double x; };\n};\n", 2, "@final")

    def test_appendable_struct(self):
        self.expect_error("module stride {\n  @appendable\n  struct A { double x; };\n};\n", 3,
                          "@final")

    def test_unbounded_string(self):
        self.expect_error("module stride {\n  @final\n  struct A {\n    string name;\n  };\n};\n",
                          4, "unbounded strings")

    def test_sequence(self):
        self.expect_error(
            "module stride {\n  @final\n  struct A {\n    sequence<double> x;\n  };\n};\n", 4,
            "unknown type")

    def test_multidimensional_array(self):
        self.expect_error(
            "module stride {\n  @final\n  struct A {\n    double m[3][3];\n  };\n};\n", 4,
            "multi-dimensional")

    def test_second_module(self):
        self.expect_error("module stride {\n};\nmodule other {\n};\n", 3, "one module")


class GeneratorAccepts(unittest.TestCase):
    def test_stride_idl_generates_every_output(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([sys.executable, str(GEN), str(IDL), tmp],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            for rel in ["include/stride/msg/messages.hpp", "src/messages.cpp",
                        "include/stride/msg/fastdds_convert.hpp",
                        "include/stride/msg/cyclone_convert.hpp",
                        "include/stride/msg/test_pattern.hpp"]:
                self.assertTrue((Path(tmp) / rel).stat().st_size > 0, rel)
            header = (Path(tmp) / "include/stride/msg/messages.hpp").read_text()
            self.assertIn("struct RobotState {", header)
            self.assertIn("CONTACT_LEFT_STANCE = 2,", header)
            self.assertIn("BoundedString<31> source_id{};", header)


if __name__ == "__main__":
    unittest.main(verbosity=1)
