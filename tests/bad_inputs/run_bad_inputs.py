#!/usr/bin/env python3
# Copyright (c) 2026 mocap-render authors. MIT licence.
"""Runs the malformed and hostile inputs of tests/bad_inputs/cases.txt and cases.d/*.txt
through the real binary.

Each case runs in a fresh temporary folder ({tmp}) and must:
  - exit with the expected code (never a signal: a crash fails; so does running past --timeout);
  - for a failure, print exactly one line on stderr, "error: ...", containing the expected
    fragments (`stderr`, `stderr~`), and leave no file named by `absent`;
  - for a success, print nothing on stderr, or, where the case expects warnings (`warning`), only
    "warning: ..." lines, each expected fragment in one of them;
  - keep every `keep` file byte-identical, and leave no temporary output (".NAME.tmp-*") anywhere
    under {tmp} or beside any output it names (`absent`, `keep`, -o/--output/--diff).

The case format is described at the top of cases.txt; a key that could never be checked (stderr
for a case that must succeed, warning for one that must fail) is a manifest error. As root,
`needs: nonroot` cases run under the throwaway uid 65534 (see Unprivileged). Usage:
  run_bad_inputs.py --binary BIN [--cases FILE]... [--data DIR] [--timeout S] [--memory-mb MB]
                    [--filter SUBSTRING] [-v]
--memory-mb caps each case's address space (RLIMIT_AS; 0 = off, as under AddressSanitizer, which
reserves terabytes of address space), so input that makes memory grow without bound fails.
"""

import argparse
import hashlib
import os
import re
import resource
import shlex
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


# --- Generators for inputs too big (or too many) to commit -----------------------------------


def gen_truncate(src, size, dst):
    """The first SIZE bytes of SRC."""
    with open(src, "rb") as f:
        data = f.read(int(size))
    with open(dst, "wb") as f:
        f.write(data)


def gen_write(dst, text):
    """TEXT with Python escapes (\\n, \\x00, ...) decoded, as bytes (latin-1)."""
    data = text.encode("latin-1").decode("unicode_escape").encode("latin-1")
    with open(dst, "wb") as f:
        f.write(data)


def gen_copy(src, dst):
    shutil.copyfile(src, dst)


def gen_mkdir(path):
    os.makedirs(path, exist_ok=True)


def gen_chmod(mode, path):
    os.chmod(path, int(mode, 8))


def gen_asf_bones(count, shape, dst):
    """An ASF with COUNT bones b0..b{COUNT-1}, each with dof rx: SHAPE 'flat' (all children of
    root), 'flat-nodof' (the same without dofs), 'chain' (each the child of the one before), or
    'cycle' (a chain whose first bone is also the last's child: no path to the root)."""
    count = int(count)
    out = [":version 1.10\n:name generated\n:units\n  length 1\n  angle deg\n:root\n"
           "  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n"
           ":bonedata\n"]
    for i in range(count):
        dof = "" if shape.endswith("-nodof") else "    dof rx\n"
        out.append(f"  begin\n    id {i + 1}\n    name b{i}\n    direction 0 1 0\n"
                   f"    length 0.01\n    axis 0 0 0 XYZ\n{dof}  end\n")
    out.append(":hierarchy\n  begin\n")
    if shape in ("flat", "flat-nodof"):
        for start in range(0, count, 64):
            out.append("    root " + " ".join(f"b{i}" for i in range(start, min(count, start + 64)))
                       + "\n")
    elif shape == "chain":
        out.append("    root b0\n")
        for i in range(1, count):
            out.append(f"    b{i - 1} b{i}\n")
    elif shape == "cycle":
        for i in range(1, count):
            out.append(f"    b{i - 1} b{i}\n")
        out.append(f"    b{count - 1} b0\n")
    else:
        raise ValueError(f"asf_bones: unknown shape {shape}")
    out.append("  end\n")
    with open(dst, "w") as f:
        f.write("".join(out))


def gen_amc_frames(count, kind, dst):
    """An AMC for data/skeleton.asf (kind 'root': a root line per frame) or for a bone-less,
    channel-less skeleton (kind 'bare': frame lines with one 'b0' line each, see asf bare below)
    or frame number lines only after a first real frame (kind 'claims')."""
    count = int(count)
    with open(dst, "w") as f:
        f.write(":FULLY-SPECIFIED\n:DEGREES\n")
        if kind == "root":
            f.writelines(f"{i}\nroot 0 0 0 0 0 0\n" for i in range(1, count + 1))
        elif kind == "bare":
            f.writelines(f"{i}\nb0\n" for i in range(1, count + 1))
        elif kind == "claims":
            f.write("1\nroot 0 0 0 0 0 0\n")
            f.writelines(f"{i}\n" for i in range(2, count + 1))
            f.write("root 0 0 0 0 0 0\n")
        else:
            raise ValueError(f"amc_frames: unknown kind {kind}")


def gen_repeat(text, count, dst):
    """TEXT (escapes decoded) repeated COUNT times."""
    data = text.encode("latin-1").decode("unicode_escape").encode("latin-1")
    with open(dst, "wb") as f:
        chunk = data * 4096
        count = int(count)
        while count >= 4096:
            f.write(chunk)
            count -= 4096
        f.write(data * count)


def gen_nested_tables(depth, dst):
    """One table header DEPTH tables deep: [a.a.a...a]."""
    with open(dst, "w") as f:
        f.write("[" + "a." * (int(depth) - 1) + "a]\nk = 1\n")


def gen_sparse(size, dst):
    """A sparse file of SIZE bytes (zeros): a huge input that costs no disk."""
    with open(dst, "wb") as f:
        f.truncate(int(size))


def gen_png(width, height, dst):
    """A black PNG of WIDTH x HEIGHT (RGB, 8-bit). Up to 4 M pixels it is complete; a larger one
    only claims its size, with one tiny IDAT: a decoder that trusts the header allocates
    width x height x 3 bytes."""
    import struct
    import zlib

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    width, height = int(width), int(height)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    if width * height <= 4 << 20:
        row = b"\x00" * (1 + 3 * width)
        idat = zlib.compress(row * height)
    else:
        idat = zlib.compress(b"\x00" * 64)
    with open(dst, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) +
                chunk(b"IEND", b""))


def gen_mkfifo(path):
    os.mkfifo(path)


def gen_symlink(target, path):
    os.symlink(target, path)


# Devices the mknod step may stand in for, when it is not root (who alone may make devices): a
# link to the system's own device. (An unprivileged run cannot replace /dev's files.)
SYSTEM_DEVICES = {("c", 1, 3): "/dev/null", ("c", 1, 5): "/dev/zero", ("c", 1, 7): "/dev/full",
                  ("c", 1, 9): "/dev/urandom"}


def gen_mknod(path, kind, major, minor):
    """A character (c) or block (b) device node: mknod DIR/null c 1 3 is a copy of /dev/null."""
    major, minor = int(major), int(minor)
    mode = (stat.S_IFCHR if kind == "c" else stat.S_IFBLK) | 0o666
    try:
        os.mknod(path, mode, os.makedev(major, minor))
    except PermissionError:
        os.symlink(SYSTEM_DEVICES[(kind, major, minor)], path)


def gen_fifo_reader(path, limit=None):
    """A FIFO with a reader (a thread) that reads it to its end and discards it, or, given LIMIT,
    closes it after LIMIT bytes (its writer then gets EPIPE)."""
    import threading
    os.mkfifo(path)

    def read():
        with open(path, "rb") as f:
            if limit is not None:
                f.read(int(limit))
                return
            while f.read(1 << 16):
                pass

    threading.Thread(target=read, daemon=True).start()


GENERATORS = {
    "mkfifo": gen_mkfifo,
    "symlink": gen_symlink,
    "mknod": gen_mknod,
    "fifo_reader": gen_fifo_reader,
    "truncate": gen_truncate,
    "write": gen_write,
    "copy": gen_copy,
    "mkdir": gen_mkdir,
    "chmod": gen_chmod,
    "asf_bones": gen_asf_bones,
    "amc_frames": gen_amc_frames,
    "repeat": gen_repeat,
    "sparse": gen_sparse,
    "nested_tables": gen_nested_tables,
    "png": gen_png,
}


# --- The manifest ---------------------------------------------------------------------------


class Case:
    def __init__(self, name, line):
        self.name = name
        self.line = line
        self.run = None
        self.exit = None  # a set of allowed codes
        self.stderr = []  # fragments the error line must contain
        self.stderr_re = []
        self.warning = []  # fragments the warnings of a success must contain
        self.absent = []
        self.keep = []
        self.setup = []
        self.each = None
        self.needs = []  # "nonroot", "file:PATH"
        self.known = None  # the reason a known open bug makes this case fail


def parse_manifest(path):
    cases = []
    current = None
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            stripped = line.strip()
            if not stripped or stripped.startswith("#"):
                continue
            m = re.fullmatch(r"\[([A-Za-z0-9_.\-]+)\]", stripped)
            if m:
                current = Case(m.group(1), number)
                cases.append(current)
                continue
            m = re.fullmatch(r"([a-z_~]+)\s*:\s*(.*)", stripped)
            if not m or current is None:
                sys.exit(f"{path}:{number}: expected [name] or 'key: value', found {line!r}")
            key, value = m.group(1), m.group(2)
            if key == "run":
                current.run = value
            elif key == "exit":
                current.exit = {int(v) for v in value.split("|")}
            elif key == "stderr":
                current.stderr.append(value)
            elif key == "stderr~":
                current.stderr_re.append(value)
            elif key == "warning":
                current.warning.append(value)
            elif key == "absent":
                current.absent.extend(value.split())
            elif key == "keep":
                current.keep.extend(value.split())
            elif key == "setup":
                current.setup.append(value)
            elif key == "each":
                current.each = value
            elif key == "known":
                current.known = value
            elif key == "needs":
                current.needs.extend(value.split())
            else:
                sys.exit(f"{path}:{number}: unknown key {key!r}")
    names = set()
    for c in cases:
        if c.run is None or c.exit is None:
            sys.exit(f"{path}:{c.line}: case [{c.name}] needs run: and exit:")
        if c.name in names:
            sys.exit(f"{path}:{c.line}: duplicate case [{c.name}]")
        names.add(c.name)
        # Keys checked only on a failure, or only on a success, must be able to apply.
        if c.exit == {0} and (c.stderr or c.stderr_re or c.absent):
            sys.exit(f"{path}:{c.line}: case [{c.name}] must succeed: its stderr, stderr~ and "
                     f"absent would never be checked")
        if c.warning and 0 not in c.exit:
            sys.exit(f"{path}:{c.line}: case [{c.name}] must fail: its warning would never be "
                     f"checked")
        for need in c.needs:
            if need != "nonroot" and not need.startswith("file:"):
                sys.exit(f"{path}:{c.line}: case [{c.name}]: unknown need {need!r}")
    return cases


def cut_offsets(words, places):
    """The values of `offsets FILE N [mid-line|line-end] [keeps REGEX] [drops REGEX]`: the byte
    counts 0 < V < size(FILE) to cut FILE at, those that pass every filter (mid-line: the cut
    file's last byte is not a line break; line-end: it is; keeps: the kept part holds the first
    match of REGEX in FILE; drops: the part cut off begins with a match of REGEX); N of them
    spread evenly (never the first), plus those of 1, 2, 7, 16, 33 that pass and the last two."""
    with open(substitute(words[1], places), "rb") as f:
        data = f.read().decode("latin-1")
    n = int(words[2])
    tests = []
    rest = words[3:]
    while rest:
        word = rest.pop(0)
        if word == "mid-line":
            tests.append(lambda v: data[v - 1] != "\n")
        elif word == "line-end":
            tests.append(lambda v: data[v - 1] == "\n")
        elif word in ("keeps", "drops") and rest:
            pattern = re.compile(rest.pop(0))
            if word == "keeps":
                found = pattern.search(data)
                end = found.end() if found else len(data) + 1
                tests.append(lambda v, end=end: v >= end)
            else:
                tests.append(lambda v, pattern=pattern: pattern.match(data, v) is not None)
        else:
            raise ValueError(f"offsets: unexpected {word!r} (expected mid-line, line-end, "
                             f"keeps REGEX or drops REGEX)")
    cuts = [v for v in range(1, len(data)) if all(test(v) for test in tests)]
    if not cuts:
        raise ValueError("offsets: no offset passes the filters")
    passing = set(cuts)
    values = {cuts[len(cuts) * (i + 1) // (n + 1)] for i in range(n)}
    values |= {v for v in (1, 2, 7, 16, 33) if v in passing} | set(cuts[-2:])
    return sorted(values)


def expand_each(case, places):
    """`each: offsets FILE N ...` (see cut_offsets) or `each: V1 V2 ...`; {each} in the case's
    fields is replaced by each value."""
    if case.each is None:
        return [(case.name, None)]
    words = case.each.split()
    values = cut_offsets(words, places) if words[0] == "offsets" else words
    return [(f"{case.name}@{v}", str(v)) for v in values]


def substitute(text, places, each=None):
    out = text
    for key, value in places.items():
        out = out.replace("{" + key + "}", value)
    if each is not None:
        out = out.replace("{each}", each)
    return out


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def output_folders(argv, cwd):
    """The folders of the outputs named on a command line (-o, --output, --diff)."""
    folders = []
    for i, arg in enumerate(argv):
        value = None
        if arg in ("-o", "--output", "--diff") and i + 1 < len(argv):
            value = argv[i + 1]
        elif arg.startswith(("--output=", "--diff=")):
            value = arg.split("=", 1)[1]
        if value and value != "-":
            folders.append(os.path.dirname(os.path.join(cwd, value)) or ".")
    return folders


def temp_leftovers(tmp, folders):
    """The temporary outputs (".NAME.tmp-*") anywhere under `tmp` and in `folders`."""
    found = set()
    for root, dirs, files in os.walk(tmp):
        found.update(os.path.join(root, name) for name in dirs + files
                     if name.startswith(".") and ".tmp-" in name)
    for folder in set(folders):
        try:
            names = os.listdir(folder)
        except OSError:  # absent, or closed to a runner that is not root
            continue
        found.update(os.path.join(folder, name) for name in names
                     if name.startswith(".") and ".tmp-" in name)
    return sorted(found)


class Unprivileged:
    """Runs the `needs: nonroot` cases when the runner is root, who may read and write anything:
    the binary runs under the throwaway uid and gid 65534 (nobody), with no supplementary groups
    (subprocess's user, group and extra_groups: setgroups, setregid, setreuid before exec), in a
    per-case folder given to that uid after the setup steps (so a `chmod 555` folder is one it may
    not write). That uid must reach the binary, the data and the case files: where it cannot (a
    checkout under /root, say) they are copied, once, to a world-readable temporary folder, and
    the per-case folders made there too."""

    UID = GID = 65534

    def __init__(self, args, places):
        self.args = args
        self.places = places
        self.stage = None  # the copies, when made
        self.checked = False
        self.binary = args.binary
        self.work = args.work
        self.problem = None  # why these cases cannot run, if they cannot

    def run_as(self, argv, **kwargs):
        return subprocess.run(argv, user=self.UID, group=self.GID, extra_groups=[], **kwargs)

    def reaches(self, binary, folders):
        """True when the uid may run `binary` and read and enter every folder."""
        script = 'test -x "$0" || exit 1; for d; do test -r "$d" -a -x "$d" || exit 1; done'
        try:
            proc = self.run_as(["/bin/sh", "-c", script, binary] + folders,
                               stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, timeout=30)
        except (OSError, subprocess.SubprocessError) as e:
            self.problem = f"cannot start a process as uid {self.UID}: {e}"
            return False
        return proc.returncode == 0

    def prepare(self):
        """Finds (or makes) a place the uid reaches; sets self.problem when there is none."""
        if self.checked:
            return
        self.checked = True
        work = self.args.work or tempfile.gettempdir()
        folders = [self.places["data"], self.places["cases"], work]
        if self.reaches(self.binary, folders) or self.problem:
            return
        base = tempfile.gettempdir()
        self.stage = tempfile.mkdtemp(prefix="bad_inputs_unprivileged_", dir=base)
        os.chmod(self.stage, 0o755)
        # The binary with the modules it loads from its own folder (libmocap_oiio.so).
        binary_dir = os.path.join(self.stage, "bin")
        os.makedirs(binary_dir)
        folder = os.path.dirname(self.args.binary)
        for name in os.listdir(folder):
            if name.startswith("lib") and ".so" in name:
                shutil.copy(os.path.join(folder, name), binary_dir)
        self.binary = shutil.copy(self.args.binary, binary_dir)
        self.places = dict(self.places,
                           data=shutil.copytree(self.places["data"],
                                                os.path.join(self.stage, "data")),
                           cases=shutil.copytree(self.places["cases"],
                                                 os.path.join(self.stage, "cases")))
        self.work = os.path.join(self.stage, "work")
        os.makedirs(self.work)
        for root, dirs, files in os.walk(self.stage):
            for d in dirs:
                os.chmod(os.path.join(root, d), 0o755)
            for f in files:
                path = os.path.join(root, f)
                os.chmod(path, os.stat(path).st_mode | 0o444)
        if not self.reaches(self.binary, [self.places["data"], self.places["cases"],
                                          self.work]):
            self.problem = (f"uid {self.UID} cannot reach {self.binary} or the data even when "
                            f"copied to {self.stage} (is {base} closed to it?)")

    def give(self, tmp):
        """Gives the per-case folder and all in it to the uid, keeping every mode."""
        for root, dirs, files in os.walk(tmp):
            for name in dirs + files:
                os.lchown(os.path.join(root, name), self.UID, self.GID)
        os.lchown(tmp, self.UID, self.GID)

    def close(self):
        if self.stage:
            shutil.rmtree(self.stage, ignore_errors=True)


def run_case(name, case, each, args, places_base, unprivileged):
    """Returns (status, message): status 'pass', 'fail' or 'skip'. `unprivileged` is an
    Unprivileged when the runner is root, else None."""
    binary, work = args.binary, args.work
    drop = unprivileged is not None and "nonroot" in case.needs
    if drop:
        unprivileged.prepare()
        if unprivileged.problem:
            return "skip", f"runs as root, and {unprivileged.problem}"
        binary, work, places_base = unprivileged.binary, unprivileged.work, unprivileged.places
    for need in case.needs:
        if need.startswith("file:"):
            path = substitute(need[5:], places_base, each)
            if not os.path.exists(path):
                return "skip", f"{path} is absent"
    tmp = tempfile.mkdtemp(prefix="bad_input_", dir=work)
    places = dict(places_base, tmp=tmp)
    try:
        for step in case.setup:
            words = shlex.split(substitute(step, places, each))
            gen = GENERATORS.get(words[0])
            if gen is None:
                return "fail", f"unknown setup step {words[0]!r}"
            try:
                gen(*words[1:])
            except (TypeError, ValueError, OSError) as e:
                return "fail", f"setup step {step!r} failed (quote text with spaces): {e}"
        keep = [substitute(p, places, each) for p in case.keep]
        absent = [substitute(p, places, each) for p in case.absent]
        before = {p: digest(p) for p in keep}
        argv = [binary] + shlex.split(substitute(case.run, places, each))
        as_user = {}
        if drop:
            unprivileged.give(tmp)
            as_user = dict(user=unprivileged.UID, group=unprivileged.GID, extra_groups=[])

        def limit():
            if args.memory_mb > 0:
                limit_bytes = args.memory_mb << 20
                resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))

        env = dict(os.environ)
        if "ASAN_OPTIONS" in env and len(argv) > 1 and argv[1] in ("render", "compare"):
            # Mesa and the image libraries keep process-lifetime allocations (see
            # scripts/test-sanitize); ASan and UBSan still check these runs.
            env["ASAN_OPTIONS"] += ":detect_leaks=0"
        started = time.monotonic()
        try:
            proc = subprocess.run(argv, cwd=tmp, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, timeout=args.timeout, preexec_fn=limit,
                                  env=env, **as_user)
        except subprocess.TimeoutExpired as e:
            return "fail", f"timed out after {args.timeout} s (stderr: {e.stderr!r:.300})"
        seconds = time.monotonic() - started
        err = proc.stderr.decode("utf-8", "replace")
        problems = []
        if proc.returncode < 0:
            try:
                sig = signal.Signals(-proc.returncode).name
            except ValueError:
                sig = str(-proc.returncode)
            problems.append(f"killed by signal {sig}")
        elif proc.returncode not in case.exit:
            problems.append(f"exit code {proc.returncode}, expected "
                            f"{'|'.join(str(c) for c in sorted(case.exit))}")
        lines = err.splitlines()
        if proc.returncode != 0:
            if len(lines) != 1 or not lines[0].startswith("error: "):
                problems.append(f"stderr is not exactly one 'error: ...' line: {err!r:.600}")
            else:
                for fragment in case.stderr:
                    fragment = substitute(fragment, places, each)
                    if fragment not in lines[0]:
                        problems.append(f"stderr lacks {fragment!r} (it says {lines[0]!r})")
                for pattern in case.stderr_re:
                    if not re.search(substitute(pattern, places, each), lines[0]):
                        problems.append(f"stderr does not match /{pattern}/")
            for path in absent:
                if os.path.lexists(path):
                    problems.append(f"{path} exists after a failed run")
        else:
            warnings = [line for line in lines if line.startswith("warning: ")]
            if len(warnings) != len(lines):
                problems.append(f"a success printed more than 'warning: ...' lines on stderr: "
                                f"{err!r:.600}")
            elif warnings and not case.warning:
                problems.append(f"unexpected warnings (a `warning:` key expects them): "
                                f"{err!r:.600}")
            for fragment in case.warning:
                fragment = substitute(fragment, places, each)
                if not any(fragment in line for line in warnings):
                    problems.append(f"no warning contains {fragment!r} (stderr: {err!r:.600})")
        for path in keep:
            if not os.path.exists(path):
                problems.append(f"{path} was removed")
            elif digest(path) != before[path]:
                problems.append(f"{path} was changed")
        folders = [os.path.dirname(p) or "." for p in absent + keep] + output_folders(argv, tmp)
        leftovers = temp_leftovers(tmp, folders)
        if leftovers:
            problems.append(f"temporary files left: {leftovers}")
        summary = f"exit {proc.returncode} in {seconds:.2f} s: {lines[0] if lines else ''}"
        if problems:
            cmd = " ".join(shlex.quote(a) for a in argv)
            return "fail", "; ".join(problems) + f"\n    command: {cmd}\n    {summary}"
        return "pass", summary
    finally:
        # Restore the owner's permissions so a read-only or closed folder can be removed.
        for root, dirs, _ in os.walk(tmp):
            for d in dirs:
                path = os.path.join(root, d)
                try:
                    os.chmod(path, os.stat(path).st_mode | stat.S_IRWXU)
                except OSError:
                    pass
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", required=True)
    parser.add_argument("--cases", action="append",
                        help="a case file (repeatable; default: cases.txt and cases.d/*.txt)")
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "data"))
    parser.add_argument("--work", default=None, help="folder for the per-case temp folders")
    parser.add_argument("--timeout", type=float, default=20.0)
    parser.add_argument("--memory-mb", type=int, default=4096)
    parser.add_argument("--filter", default="")
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    args.binary = os.path.abspath(args.binary)
    if args.work:
        args.work = os.path.abspath(args.work)  # {tmp} is also the cases' working directory
        os.makedirs(args.work, exist_ok=True)
    if not args.cases:
        extra = os.path.join(HERE, "cases.d")
        args.cases = [os.path.join(HERE, "cases.txt")] + sorted(
            os.path.join(extra, n) for n in (os.listdir(extra) if os.path.isdir(extra) else [])
            if n.endswith(".txt"))
    places = {
        "data": os.path.abspath(args.data),
        "cases": os.path.join(HERE, "files"),
    }
    expanded = []
    names = {}
    for path in args.cases:
        for case in parse_manifest(path):
            if case.name in names:
                sys.exit(f"{path}:{case.line}: case [{case.name}] is also in {names[case.name]}")
            names[case.name] = path
            try:
                expanded.extend((case, name, each) for name, each in expand_each(case, places))
            except (ValueError, IndexError, OSError, re.error) as e:
                sys.exit(f"{path}:{case.line}: case [{case.name}]: bad each: {e}")
    unprivileged = Unprivileged(args, places) if os.geteuid() == 0 else None
    counts = {"pass": 0, "fail": 0, "skip": 0, "known": 0}
    failures = []
    try:
        for case, name, each in expanded:
            if args.filter and args.filter not in name:
                continue
            status, message = run_case(name, case, each, args, places, unprivileged)
            if case.known and status == "fail":
                status, message = "known", f"known bug ({case.known}): {message}"
            elif case.known and status == "pass":
                status, message = "fail", f"passes now: remove 'known: {case.known}'"
            counts[status] += 1
            if status == "fail":
                failures.append((name, message))
                print(f"FAIL {name}: {message}", flush=True)
            elif status in ("skip", "known"):
                print(f"{status} {name}: {message}", flush=True)
            elif args.verbose:
                print(f"ok   {name}: {message}", flush=True)
    finally:
        if unprivileged:
            unprivileged.close()
    total = sum(counts.values())
    print(f"bad inputs: {total} cases from {len(names)} entries: {counts['pass']} passed, "
          f"{counts['fail']} failed, {counts['skip']} skipped, {counts['known']} known bugs")
    return 1 if failures or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
