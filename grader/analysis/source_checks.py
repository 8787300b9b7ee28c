"""The source's own evidence: diagnostics on the student's lines, and which task each
line's computation feeds.

A :class:`SourceNote` is one diagnostic on one line of the submission, from clang-tidy or
the compiler (C) or from the checks below on Python's AST (and ruff where it has the
rule). :func:`tasks_fed` says which tasks' targets a line computes, directly (it
assigns ``target_angle`` in the swimming or walking branch, the legs or the body) or
through the variables and macros it defines (``phase``, ``spine_offset``,
``locomotion``, a ``#define``): the grader joins a note to a failing task's first finding
only when the line feeds that task. Lines are read as text, the same way for C and
Python (names, assignments, the enclosing ``if``/``else`` by indentation), so what is
said holds for the handout's template and the ways students restructure it.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class SourceNote:
    """One diagnostic on one line of the submission."""

    #: the file's name in the submission
    file: str
    line: int
    column: int
    #: "clang-tidy", "compiler", "python-ast" or "ruff"
    tool: str
    #: the check's name (bugprone-integer-division, -Wparentheses, floor-division-in-factor)
    rule: str
    message: str
    #: the line as written (stripped)
    text: str = ""
    #: the macros the diagnostic was expanded from (clang-tidy's notes)
    macros: tuple[str, ...] = ()

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"

    def to_dict(self) -> dict[str, Any]:
        return {"file": self.file, "line": self.line, "column": self.column,
                "tool": self.tool, "rule": self.rule, "message": self.message,
                "text": self.text, "macros": list(self.macros)}

    def said(self) -> str:
        """The note in one line, as the report lists it."""
        return f"{self.file}:{self.line}:{self.column}: {self.tool}: {self.message} [{self.rule}]"


# -- which task a line feeds -------------------------------------------------------------

#: a variable the handout's template names -> the tasks whose targets it feeds
SINKS: dict[str, tuple[str, ...]] = {
    "phase": ("swim_body_wave", "walk_body", "swim_legs", "walk_legs", "amphibious_course"),
    "spine_offset": ("obstacle_avoidance",),
    "locomotion": ("amphibious_course",),
}
_IDENT = re.compile(r"[A-Za-z_]\w*")
_ASSIGN = re.compile(r"^\s*(?:(?:static|const|double|float|int|long|unsigned)\s+)*"
                     r"([A-Za-z_]\w*)\s*(?:\[[^\]]*\])?\s*(?:[-+*/%]?=)(?!=)")
_DEFINE = re.compile(r"^\s*#\s*define\s+([A-Za-z_]\w*)(?:\([^)]*\))?\s*(.*)$")
_BRANCH = re.compile(r"^\s*(?:\}\s*)?(if|elif|else\s+if|else)\b(.*)$")


def _code(raw: str) -> str:
    """A line without its comments (C's // and /* */ on the line, Python's #)."""
    if raw.lstrip().startswith("#"):
        return raw if re.match(r"\s*#\s*define\b", raw) else ""
    code = re.sub(r"/\*.*?\*/", " ", raw)
    code = re.sub(r"/\*.*$", "", code)
    return re.sub(r"//.*$|#.*$", "", code)


def _statements(text: str, c: bool) -> list[tuple[int, list[int], str, str]]:
    """(first line, its physical lines, code joined, first raw line) of each statement:
    a C statement runs to its ``;`` or brace, a Python one while brackets are open or a
    line ends in a backslash."""
    out: list[tuple[int, list[int], str, str]] = []
    lines = text.splitlines()
    k = 0
    while k < len(lines):
        raw = lines[k]
        code = _code(raw)
        numbers = [k + 1]
        depth = code.count("(") + code.count("[") - code.count(")") - code.count("]")
        stripped = code.strip()
        c_open = (c and stripped and not stripped.endswith((";", "{", "}", ":"))
                  and not stripped.startswith("#") and "=" in stripped
                  and not re.match(r"(if|for|while|else|elif|def|return)\b", stripped))
        while k + 1 < len(lines) and (depth > 0 or code.rstrip().endswith("\\") or c_open):
            k += 1
            more = _code(lines[k])
            numbers.append(k + 1)
            code = f"{code.rstrip().rstrip(chr(92))} {more.strip()}"
            depth += more.count("(") + more.count("[") - more.count(")") - more.count("]")
            if not more.strip() or more.strip().endswith((";", "{", "}")):
                c_open = False
        out.append((numbers[0], numbers, code, raw))
        k += 1
    return out


@dataclass
class _Line:
    number: int
    text: str
    indent: int
    defines: str | None
    uses: set[str]


@dataclass
class SourceFlow:
    """Which tasks each line of one source file feeds."""

    lines: list[_Line]
    _names: dict[str, set[str]] = field(default_factory=dict)

    #: physical line number -> the statement (index into ``lines``) it belongs to
    _statement_of: dict[int, int] = field(default_factory=dict)

    @classmethod
    def of(cls, text: str, language: str) -> SourceFlow:
        """The flow of ``text``, a ``language`` ("c" or "python") source."""
        out: list[_Line] = []
        where: dict[int, int] = {}
        for first, numbers, code, raw in _statements(text, language == "c"):
            define = _DEFINE.match(code)
            assign = _ASSIGN.match(code)
            if define:
                name, rest = define.group(1), define.group(2)
            elif assign:
                name, rest = assign.group(1), code[assign.end():]
            else:
                name, rest = None, code
            uses = set(_IDENT.findall(rest))
            if assign and "[" in code[:assign.end()]:  # target_angle[i] = ...: i is used
                uses |= set(_IDENT.findall(code[:assign.end()])) - {name}
            for n in numbers:
                where[n] = len(out)
            out.append(_Line(first, raw, len(raw) - len(raw.lstrip()), name, uses))
        return cls(out, _statement_of=where)

    def _mode(self, line: _Line) -> str | None:
        """SWIM or WALK: the branch of ``if locomotion == ...`` the line is in, if any."""
        indent = line.indent
        seen_else = False
        for other in reversed(self.lines[:self._statement_of[line.number]]):
            if not other.text.strip() or other.indent >= indent:
                continue
            m = _BRANCH.match(other.text)
            if not m:
                indent = other.indent
                continue
            kind, cond = m.group(1), m.group(2)
            if kind == "else":
                seen_else = True
                indent = other.indent + 1  # look for its if at the same indentation
                continue
            if re.search(r"elevation|WATER_LEVEL|gps", cond):
                return "SWITCH"  # the given mode switch: what it sets is the course's
            for mode, other_mode in (("SWIM", "WALK"), ("WALK", "SWIM")):
                if re.search(rf"locomotion\s*==\s*{mode}\b", cond):
                    return other_mode if seen_else else mode
            indent = other.indent
        return None

    def _target_tasks(self, line: _Line) -> set[str]:
        """The tasks a line assigning target_angle feeds: body or legs, swim or walk."""
        m = re.search(r"target_angle\s*\[\s*([^\]]*)\]", line.text)
        if not m:
            return set()
        index = m.group(1).strip()
        legs = index.isdigit() and int(index) >= 6
        body = index.isdigit() and int(index) < 6
        if not index.isdigit():  # a loop variable: the loop's range says which
            for other in reversed(self.lines[:self._statement_of[line.number]]):
                loop = re.search(r"\bfor\s*\(\s*\w+\s*=\s*(\d+)|"
                                 r"\bfor\s+\w+\s+in\s+range\(\s*(?:(\d+)\s*,|[^,)]*\))",
                                 other.text)
                if loop and other.indent < line.indent:
                    start = int(loop.group(1) or loop.group(2) or 0)
                    legs, body = start >= 6, start < 6
                    break
            else:
                legs = body = True
        mode = self._mode(line)
        if mode == "SWITCH":
            return {"amphibious_course"}
        tasks: set[str] = set()
        if body:
            tasks |= {"swim_body_wave"} if mode == "SWIM" else {"walk_body"} if mode == "WALK" \
                else {"swim_body_wave", "walk_body"}
        if legs:
            tasks |= {"swim_legs"} if mode == "SWIM" else {"walk_legs"} if mode == "WALK" \
                else {"swim_legs", "walk_legs"}
        return tasks

    def _name_tasks(self, name: str, seen: frozenset[str] = frozenset()) -> set[str]:
        if name in self._names:
            return self._names[name]
        if name in seen:
            return set()
        if name in SINKS:  # what a sink feeds is declared: spine_offset is 0 on a clear
            return set(SINKS[name])  # bench, so it feeds no body task's measurement
        tasks: set[str] = set()
        for other in self.lines:
            if name in other.uses:
                tasks |= self._line_tasks(other, seen | {name})
        if not seen:
            self._names[name] = tasks
        return tasks

    def _block_tasks(self, line: _Line, seen: frozenset[str]) -> set[str]:
        """What the statements an ``if``/``while`` decides feed (its else branches too):
        a condition that is wrong decides every target computed under it."""
        start = self._statement_of[line.number]
        tasks: set[str] = set()
        for other in self.lines[start + 1:]:
            if not other.text.strip():
                continue
            if other.indent <= line.indent and not _BRANCH.match(other.text) \
                    and other.text.strip() != "}":
                break
            if other.indent > line.indent:
                tasks |= self._line_tasks(other, seen)
        return tasks

    def _line_tasks(self, line: _Line, seen: frozenset[str] = frozenset()) -> set[str]:
        if re.match(r"\s*(?:\}\s*)?(?:if|elif|else\s+if|while)\b", line.text):
            return self._block_tasks(line, seen)
        tasks = self._target_tasks(line)
        if line.defines and line.defines != "target_angle":
            tasks |= self._name_tasks(line.defines, seen)
        return tasks

    def tasks_fed(self, number: int, macros: tuple[str, ...] = ()) -> set[str]:
        """The tasks whose targets line ``number`` computes (through ``macros`` too)."""
        if number not in self._statement_of:
            return set()
        tasks = self._line_tasks(self.lines[self._statement_of[number]])
        for macro in macros:
            tasks |= self._name_tasks(macro)
        return tasks


# -- Python's own evidence, from the AST -------------------------------------------------

#: rule -> what it means, in the student's terms
PYTHON_RULES: dict[str, str] = {
    "floor-division-in-factor": (
        "// is an integer (floor) division: i // L is 0 until i reaches L, 2 // 3 is 0"),
    "missing-parentheses": (
        "x / 2 * pi is (x / 2) * pi: write x / (2 * pi) if that is meant"),
    "abs-of-difference": (
        "abs() of a difference keeps its size and drops its sign, so both sides give "
        "the same bend"),
    "int-truncation": "int() truncates toward 0: int(0.6) is 0",
    "assignment-in-if-condition": (
        "(x := value) in an if assigns and is then always the value's truth: use =="),
}


def _is_pi(node: ast.AST) -> bool:
    return (isinstance(node, ast.Attribute) and node.attr == "pi") or (
        isinstance(node, ast.Name) and node.id in ("pi", "PI", "M_PI"))


def _inside_index(node: ast.AST, parents: dict[ast.AST, ast.AST]) -> bool:
    """Whether ``node`` is in a subscript's index or a range()'s argument: integer
    arithmetic there is meant."""
    while node in parents:
        parent = parents[node]
        if isinstance(parent, ast.Subscript) and node is parent.slice:
            return True
        if (isinstance(parent, ast.Call) and isinstance(parent.func, ast.Name)
                and parent.func.id in ("range", "int", "len")):
            return True
        node = parent
    return False


def python_notes(text: str, file: str) -> list[SourceNote]:
    """The AST checks' notes on a Python controller (none if it does not parse: the run
    reports a syntax error)."""
    try:
        tree = ast.parse(text)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return []
    lines = text.splitlines()
    parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
    notes: list[SourceNote] = []

    def add(node: ast.AST, rule: str) -> None:
        line = getattr(node, "lineno", 0)
        notes.append(SourceNote(file, line, getattr(node, "col_offset", 0) + 1, "python-ast",
                                rule, PYTHON_RULES[rule],
                                lines[line - 1].strip() if 0 < line <= len(lines) else ""))

    for node in ast.walk(tree):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.FloorDiv):
            if not _inside_index(node, parents):
                add(node, "floor-division-in-factor")
        elif isinstance(node, ast.AugAssign) and isinstance(node.op, ast.FloorDiv):
            add(node, "floor-division-in-factor")
        if (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult) and _is_pi(node.right)
                and isinstance(node.left, ast.BinOp) and isinstance(node.left.op, ast.Div)
                and isinstance(node.left.right, ast.Constant)
                and isinstance(node.left.right.value, int | float)):
            add(node, "missing-parentheses")
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            arg = node.args[0] if len(node.args) == 1 else None
            if node.func.id in ("abs", "fabs") and isinstance(arg, ast.BinOp) and isinstance(
                    arg.op, ast.Sub):
                add(node, "abs-of-difference")
            if node.func.id == "int" and isinstance(arg, ast.Call) and isinstance(
                    arg.func, ast.Name) and arg.func.id == "abs":
                add(node, "int-truncation")
        if isinstance(node, ast.If | ast.While) and isinstance(node.test, ast.NamedExpr):
            add(node, "assignment-in-if-condition")
    return sorted(set(notes), key=lambda n: (n.line, n.column, n.rule))


# -- the compiler's word -----------------------------------------------------------------

#: compiler warnings that speak of the student's computation (others stay notes only)
COMPILER_RULES: tuple[str, ...] = (
    "-Wparentheses", "-Wimplicit-fallthrough", "-Wabsolute-value", "-Wmisleading-indentation",
    "-Wint-in-bool-context", "-Wfloat-conversion", "-Wconversion", "-Wsequence-point",
    "-Wmaybe-uninitialized", "-Wuninitialized", "-Wdiv-by-zero",
)
_WARNING = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?P<col>\d+): warning: (?P<msg>.*?)"
                      r"(?: \[(?P<rule>-W[\w=-]+)\])?$")


def compiler_notes(warnings: list[str] | tuple[str, ...], sources: dict[str, str]
                   ) -> list[SourceNote]:
    """The compiler's warnings of the declared kinds as notes, with their lines quoted."""
    notes = []
    for raw in warnings:
        m = _WARNING.match(raw.strip())
        if not m or (m.group("rule") or "") not in COMPILER_RULES:
            continue
        file, line = m.group("file").removeprefix("./"), int(m.group("line"))
        text = sources.get(file, "").splitlines()
        notes.append(SourceNote(file, line, int(m.group("col")), "compiler", m.group("rule"),
                                m.group("msg"),
                                text[line - 1].strip() if 0 < line <= len(text) else ""))
    return notes
