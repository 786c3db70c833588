"""Input fuzzer: mutates the seed meshes (Testing/Fuzz/make_seeds.py) deterministically and runs
every mutant in a child process with a timeout, through one target:

  hcsmooth   Applications/hcsmooth, one process per mutant (.msh: --dry-run, which reads and
             validates against the CAD; .vtu: a 3-sweep smoothing to a scratch file)
  pvpython   ParaView's Python with the plugin: GmshCADMeshReader / CheckedVTUReader,
             then HierarchicalCADSmoother (many mutants per process, restarted after a crash)
  gmsh       libgmsh alone (gmsh.open from Python): shows what the pre-scan stands between

A mutant is a crash when the child dies on a signal or a sanitizer reports an error, a hang
when it outlives the timeout, and a silent failure when it fails without a message. Each
outcome is appended to OUT/results.jsonl as soon as it is known (a rerun with the same OUT
skips the mutants already there: resume); the tally of the requested range goes to
OUT/tally.json and is printed as a table; crashing and hanging mutants are kept in OUT/kept/. `--minimize FILE` shrinks one crashing input (lines, then bytes) keeping its outcome.

Usage (after make_seeds.py SEEDS BUILD/bin/hcsmooth):
  python3 Testing/Fuzz/fuzz_inputs.py --seeds SEEDS --out OUT --count 10000 --target hcsmooth \
      --binary BUILD/bin/hcsmooth [--kinds msh|vtu|all] [--jobs 2] [--timeout 60]
  python3 Testing/Fuzz/fuzz_inputs.py ... --target pvpython --plugin PLUGIN.so
  python3 Testing/Fuzz/fuzz_inputs.py --minimize FILE --cad CAD --target hcsmooth --binary ...
"""
import argparse
import collections
import concurrent.futures
import json
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
INTERESTING = ["-2147483648", "-2147483647", "-5", "-1", "0", "1", "2", "3", "7", "255",
               "65536", "2147483647", "2147483648", "4294967295", "4294967296",
               "9223372036854775807", "18446744073709551615", "18446744073709551616",
               "100000000000", "1e11", "1e300", "-1e300", "nan", "inf", "-inf", "1.5", "0x10",
               "", "x", "+3", "--1"]
INTERESTING_WORDS = [-2147483648, -5, -1, 0, 1, 2, 3, 7, 2147483647, 4294967295,
                     2**31, 2**32, 2**63 - 1, 2**64 - 1, 10**11]
SECTIONS = [b"$Nodes", b"$EndNodes", b"$Elements", b"$EndElements", b"$Entities",
            b"$EndEntities", b"$MeshFormat", b"$EndMeshFormat", b"$PhysicalNames",
            b"$Periodic", b"$NodeData", b"$PartitionedEntities", b"$ParametricNodes",
            b"$ELM", b"$NOD", b"$Comments", b"$GhostElements", b"$Parametrizations"]


# ---- mutations ------------------------------------------------------------------------------
def numeric_spans(data):
    """(start, end) of every number-like token of a text file."""
    return [m.span() for m in re.finditer(rb"[-+]?[0-9][0-9.eE+-]*", data)]


def header_spans(data):
    """Number tokens on the line after a section header or on short block-header lines: counts
    and tags, where the interesting bugs are."""
    spans = []
    lines = data.split(b"\n")
    offset = 0
    previous = b""
    for line in lines:
        if previous.startswith(b"$") or len(line.split()) == 4:
            for m in re.finditer(rb"[-+]?[0-9][0-9.eE+-]*", line):
                spans.append((offset + m.start(), offset + m.end()))
        previous = line
        offset += len(line) + 1
    return spans


def text_region(data):
    """The part of the file a text mutation may touch (all of it, binary or not)."""
    return data


def replace_number(data, rng, spans):
    if not spans:
        return data, "no number"
    start, end = rng.choice(spans)
    old = data[start:end]
    choice = rng.random()
    if choice < 0.6:
        new = rng.choice(INTERESTING).encode()
    else:
        try:
            value = int(old)
            new = str(rng.choice([value + 1, value - 1, value * 2, value * 1000, -value])).encode()
        except ValueError:
            new = rng.choice([b"1e308", b"-0", b"nan", b"1e-320"])
    return data[:start] + new + data[end:], "number %r->%r at %d" % (old, new, start)


def binary_word(data, rng):
    """Overwrite a 4- or 8-byte little-endian word that holds a small value (likely a count or
    a tag) with an interesting one."""
    size = rng.choice([4, 8])
    candidates = []
    for _ in range(200):
        at = rng.randrange(0, max(1, len(data) - size))
        value = int.from_bytes(data[at:at + size], "little", signed=True)
        if 0 <= value < 10**7:
            candidates.append(at)
    if not candidates:
        return data, "no word"
    at = rng.choice(candidates)
    value = rng.choice(INTERESTING_WORDS)
    word = (value & (2**(8 * size) - 1)).to_bytes(size, "little")
    return data[:at] + word + data[at + size:], "word%d=%d at %d" % (size, value, at)


NODES_PER_TYPE = {1: 2, 2: 3, 3: 4, 4: 4, 5: 8, 6: 6, 7: 5, 8: 3, 9: 6, 10: 9, 11: 10, 12: 27,
                  15: 1, 16: 8, 17: 20, 92: 64, 93: 125}


def binary_fields(data):
    """(offset, size) of the counts and tags of a binary MSH 4.1 or 2.2 file: the integers a
    structure-aware mutation aims at. Walks $Entities, $Nodes and $Elements as written by gmsh."""
    fields = []

    def section(name):
        at = data.find(b"\n" + name + b"\n")
        return -1 if at < 0 else at + len(name) + 2

    def ints(at, count, size):
        if at + count * size > len(data):  # a count already mutated: stop walking
            raise IndexError
        fields.extend((at + k * size, size) for k in range(count))
        return at + count * size

    def word(at, size):
        return int.from_bytes(data[at:at + size], "little")

    try:
        version = data.split(b"\n")[1].split()[0]
        if version == b"4.1":
            at = section(b"$Entities")
            if at > 0:
                counts = [word(at + 8 * k, 8) for k in range(4)]
                at = ints(at, 4, 8)
                for dim in range(4):
                    for _ in range(counts[dim]):
                        at = ints(at, 1, 4) + 8 * (6 if dim else 3)
                        if at > len(data):
                            raise IndexError
                        for _ in range(2 if dim else 1):
                            n = word(at, 8)
                            at = ints(ints(at, 1, 8), n, 4)
            at = section(b"$Nodes")
            if at > 0:
                blocks = word(at, 8)
                at = ints(at, 4, 8)
                for _ in range(blocks):
                    dim, parametric, n = word(at, 4), word(at + 8, 4), word(at + 12, 8)
                    at = ints(ints(at, 3, 4), 1, 8)
                    at = ints(at, n, 8) + 8 * n * (3 + (dim if parametric else 0))
                    if at > len(data):
                        raise IndexError
            at = section(b"$Elements")
            if at > 0:
                blocks = word(at, 8)
                at = ints(at, 4, 8)
                for _ in range(blocks):
                    kind, n = word(at + 8, 4), word(at + 12, 8)
                    at = ints(ints(at, 3, 4), 1, 8)
                    at = ints(at, n * (1 + NODES_PER_TYPE.get(kind, 0)), 8)
        else:
            at = section(b"$Nodes")
            if at > 0:
                end = data.index(b"\n", at)
                n = int(data[at:end])
                at = end + 1
                for _ in range(min(n, len(data) // 28)):
                    at = ints(at, 1, 4) + 24
            at = section(b"$Elements")
            if at > 0:
                end = data.index(b"\n", at)
                left = int(data[at:end])
                at = end + 1
                while left > 0:
                    kind, n, tags = word(at, 4), word(at + 4, 4), word(at + 8, 4)
                    at = ints(at, 3, 4)
                    at = ints(at, n * (1 + tags + NODES_PER_TYPE.get(kind, 0)), 4)
                    if n == 0:
                        break
                    left -= n
    except (ValueError, IndexError):
        pass
    return [(a, size) for a, size in fields if a + size <= len(data)]


def binary_field(data, rng):
    fields = binary_fields(data)
    if not fields:
        return binary_word(data, rng)
    at, size = rng.choice(fields)
    old = int.from_bytes(data[at:at + size], "little")
    value = rng.choice([-2147483648, -5, -1, 2**31, 2**32, 2**63 - 1, 2**64 - 1, 10**11,
                        old + 1, old * 2, 0] if rng.random() < 0.7 else INTERESTING_WORDS)
    word = (value & (2**(8 * size) - 1)).to_bytes(size, "little")
    return data[:at] + word + data[at + size:], "field%d=%d at %d" % (size, value, at)


def line_edit(data, rng):
    lines = data.split(b"\n")
    if len(lines) < 2:
        return data, "one line"
    i = rng.randrange(len(lines))
    j = rng.randrange(len(lines))
    op = rng.choice(["delete", "duplicate", "swap", "move", "header", "long", "nul", "crlf"])
    if op == "delete":
        del lines[i]
    elif op == "duplicate":
        lines.insert(i, lines[i])
    elif op == "swap":
        lines[i], lines[j] = lines[j], lines[i]
    elif op == "move":
        lines.insert(j, lines.pop(i))
    elif op == "header":
        lines.insert(i, rng.choice(SECTIONS))
    elif op == "long":
        lines.insert(i, b" ".join([b"1"] * rng.choice([600, 5000, 20000])))
    elif op == "nul":
        lines[i] = lines[i][:3] + b"\0" + lines[i][3:]
    else:
        lines[i] = lines[i] + b"\r"
    return b"\n".join(lines), "%s line %d/%d" % (op, i, j)


def section_edit(data, rng):
    """Drop, duplicate or cut a whole section."""
    starts = [m.start() for m in re.finditer(rb"(?m)^\$[A-Za-z]", data)]
    if len(starts) < 2:
        return data, "no sections"
    k = rng.randrange(len(starts) - 1)
    a, b = starts[k], starts[k + 1]
    op = rng.choice(["drop", "duplicate", "cut"])
    if op == "drop":
        return data[:a] + data[b:], "drop section at %d" % a
    if op == "duplicate":
        return data[:b] + data[a:b] + data[b:], "duplicate section at %d" % a
    cut = rng.randrange(a, b)
    return data[:cut] + data[b:], "cut %d..%d" % (cut, b)


def byte_edit(data, rng):
    op = rng.choice(["flip", "truncate", "insert", "delete"])
    at = rng.randrange(max(1, len(data)))
    if op == "flip":
        return data[:at] + bytes([data[at] ^ (1 << rng.randrange(8))]) + data[at + 1:], \
            "flip %d" % at
    if op == "truncate":
        return data[:at], "truncate %d" % at
    if op == "insert":
        return data[:at] + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 9))) + \
            data[at:], "insert at %d" % at
    return data[:at] + data[at + rng.randrange(1, 64):], "delete at %d" % at


def xml_edit(data, rng):
    """.vtu: attribute values, array names and element counts."""
    attributes = [m.span(1) for m in re.finditer(
        rb'(?:NumberOfPoints|NumberOfCells|NumberOfComponents|offset|RangeMin|RangeMax|'
        rb'NumberOfTuples)="([^"]*)"', data)]
    names = [m.span(1) for m in re.finditer(rb'Name="([^"]*)"', data)]
    types = [m.span(1) for m in re.finditer(rb'type="([^"]*)"', data)]
    op = rng.choice(["attribute", "name", "type"])
    if op == "attribute" and attributes:
        a, b = rng.choice(attributes)
        new = rng.choice(INTERESTING).encode()
    elif op == "name" and names:
        a, b = rng.choice(names)
        new = rng.choice([b"CADEntityDimension", b"CADEntityTag", b"CADParametricCoordinates",
                          b"Other", b""])
    elif types:
        a, b = rng.choice(types)
        new = rng.choice([b"Float32", b"Int8", b"UInt64", b"String", b"Bogus"])
    else:
        return data, "no xml"
    return data[:a] + new + data[b:], "xml %s %r->%r" % (op, data[a:b], new)


def mutate(seed_bytes, kind, rng):
    data = seed_bytes
    done = []
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        r = rng.random()
        binary = kind.endswith("b") or (kind == "vtu")
        if kind.startswith("vtu") and r < 0.45:
            data, what = xml_edit(data, rng)
        elif r < 0.4:
            data, what = replace_number(data, rng, header_spans(data))
        elif r < 0.55:
            data, what = replace_number(data, rng, numeric_spans(data))
        elif r < 0.75 and binary:
            data, what = binary_field(data, rng) if r < 0.7 else binary_word(data, rng)
        elif r < 0.85:
            data, what = line_edit(data, rng)
        elif r < 0.93:
            data, what = section_edit(data, rng)
        else:
            data, what = byte_edit(data, rng)
        done.append(what)
    return data, "; ".join(done)


# ---- running one input ----------------------------------------------------------------------
MEMORY_LIMIT = [4 << 30]  # bytes of address space per child; 0: none (sanitizer builds)


def limit_memory():
    """Runs in the child before exec: a mutant that makes a reader allocate without bound must
    fail there (bad_alloc), not push the shared machine into the OOM killer."""
    if MEMORY_LIMIT[0]:
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT[0], MEMORY_LIMIT[0]))

SANITIZER = re.compile(r"(ERROR: AddressSanitizer|runtime error:|ERROR: LeakSanitizer|"
                       r"WARNING: ThreadSanitizer)")


def classify(returncode, stderr, timed_out):
    if timed_out:
        return "hang"
    if returncode is not None and returncode < 0:
        return "crash:signal%d" % -returncode
    match = SANITIZER.search(stderr)
    if match:
        return "crash:" + match.group(1).split(":")[0].replace("ERROR", "asan").strip()
    if returncode == 0:
        return "accepted"
    return "refused" if stderr.strip() else "silent-failure"


def first_message(stderr):
    """The first error line of a child: hcsmooth's own, or the VTK error text after '): '."""
    for line in stderr.splitlines():
        if "): " in line and ("vtk" in line or "hcs" in line):
            return line.split("): ", 1)[1].strip()[:300]
        if line.startswith("hcsmooth:"):
            return line.strip()[:300]
    return stderr.strip()[:300]


class ForkServer:
    """hcsmoothForkServer (Testing/Fuzz/hcsmoothForkServer.cxx): hcsmooth's main() in a child
    forked per mutant, without the 0.2 s of dynamic loading per process. One per thread."""
    local = threading.local()

    def __init__(self, binary):
        self.binary = binary
        self.process = None

    @classmethod
    def mine(cls, binary):
        if getattr(cls.local, "server", None) is None:
            cls.local.server = ForkServer(binary)
        return cls.local.server

    def ask(self, line):
        """The server's answer to one request line, [] when the server is gone."""
        if self.process is None or self.process.poll() is not None:
            self.process = subprocess.Popen([self.binary], stdin=subprocess.PIPE,
                                            stdout=subprocess.PIPE, text=True)
        try:
            self.process.stdin.write(line + "\n")
            self.process.stdin.flush()
            return self.process.stdout.readline().split()
        except BrokenPipeError:
            return []

    def run(self, args, timeout, stderr_file):
        """(returncode as subprocess gives it: negative for a signal, None for a hang, stderr)."""
        line = "\t".join([stderr_file, str(timeout), str(MEMORY_LIMIT[0])] + args[1:])
        answer = self.ask(line)
        if not answer:
            # The server itself died (its libraries were rebuilt under it, say), not the
            # mutant's child: a fresh server runs the mutant again.
            self.process = None
            answer = self.ask(line)
        with open(stderr_file, "rb") as f:
            stderr = f.read().decode("utf-8", "replace")
        os.remove(stderr_file)
        if not answer or answer[0] not in ("exit", "signal", "hang"):
            raise RuntimeError("fork server: %r" % answer)
        if answer[0] == "hang":
            return None, stderr
        return (int(answer[1]) if answer[0] == "exit" else -int(answer[1])), stderr


FORK_SERVER = [None]  # path of hcsmoothForkServer, or None: one hcsmooth process per mutant


def run_hcsmooth(binary, path, cad, kind, timeout, scratch):
    if kind.startswith("vtu"):
        args = [binary, path, "--cad", cad, "-o", scratch, "--max-sweeps", "3", "-q"]
    else:
        args = [binary, path, "--cad", cad, "--dry-run", "-q"]
    if FORK_SERVER[0]:
        code, stderr = ForkServer.mine(FORK_SERVER[0]).run(args, timeout, scratch + ".stderr")
        if code is None:
            return "hang", first_message(stderr)
        return classify(code, stderr, False), first_message(stderr)
    try:
        p = subprocess.run(args, capture_output=True, timeout=timeout, preexec_fn=limit_memory)
        stderr = p.stderr.decode("utf-8", "replace")
        return classify(p.returncode, stderr, False), first_message(stderr)
    except subprocess.TimeoutExpired:
        return "hang", ""


# ---- batch children (pvpython, gmsh): many inputs per process --------------------------------
def run_batch(command, items, timeout, env):
    """items: [(index, path, cad, kind)]. Returns {index: (outcome, message)}. The child prints
    'START i' and 'DONE i outcome message'; a child that dies or stalls costs its current item,
    and a new child continues after it."""
    results = {}
    pending = list(items)
    while pending:
        # The list goes in a file named on the command line: pvpython replaces sys.stdin by
        # its own stream capture, which cannot be read.
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as listing:
            json.dump(pending, listing)
        # stderr to a file: a pipe nobody reads would fill up and stall the child.
        errors = tempfile.TemporaryFile()
        child = subprocess.Popen(command + [listing.name], stdin=subprocess.DEVNULL,
                                 stdout=subprocess.PIPE, stderr=errors, env=env,
                                 preexec_fn=limit_memory)
        current = None
        done_here = []
        deadline = time.time() + timeout
        os.set_blocking(child.stdout.fileno(), False)
        buffer = b""
        while True:
            chunk = child.stdout.read()
            if chunk:
                buffer += chunk
                *lines, buffer = buffer.split(b"\n")
                for line in lines:
                    text = line.decode("utf-8", "replace")
                    if text.startswith("START "):
                        current = int(text.split()[1])
                        deadline = time.time() + timeout
                    elif text.startswith("DONE "):
                        _, index, outcome, *message = text.split(" ", 3)
                        results[int(index)] = (outcome, message[0] if message else "")
                        done_here.append(int(index))
                        current = None
            if child.poll() is not None and not chunk:
                break
            if time.time() > deadline:
                child.kill()
                child.wait()
                if current is not None:
                    results[current] = ("hang", "")
                    done_here.append(current)
                break
            time.sleep(0.01)
        os.remove(listing.name)
        errors.seek(0)
        stderr = errors.read()[-20000:].decode("utf-8", "replace")
        errors.close()
        if current is not None and current not in results:
            code = child.returncode
            results[current] = (classify(code, stderr, False) if code else "crash:exit",
                                first_message(stderr))
            done_here.append(current)
        elif done_here and child.returncode is not None and child.returncode < 0:
            # Died after its last item (heap corruption found when freeing at exit): blame it.
            results[done_here[-1]] = ("crash:at-exit-signal%d" % -child.returncode,
                                      first_message(stderr))
        pending = [item for item in pending if item[0] not in results]
        if not done_here and pending:
            # The child died before its first item: count that item as its crash.
            results[pending[0][0]] = ("crash:startup", first_message(stderr))
            pending = pending[1:]
    return results


# ---- the campaign ---------------------------------------------------------------------------
def make_mutant(seeds, index, out_dir):
    seed = seeds[index % len(seeds)]
    rng = random.Random(index * 7919 + 17)
    with open(seed["file"], "rb") as f:
        data, what = mutate(f.read(), seed["format"], rng)
    ext = ".vtu" if seed["format"].startswith("vtu") else ".msh"
    path = os.path.join(out_dir, "mutants", "m%06d%s" % (index, ext))
    with open(path, "wb") as f:
        f.write(data)
    return path, seed, what


def load_results(path):
    """The results already in OUT/results.jsonl (one JSON object a line): a campaign appends
    each mutant's outcome as soon as it has it, so an interrupted run loses nothing and a rerun
    with the same arguments continues where it stopped."""
    results = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                try:
                    entry = json.loads(line)
                except ValueError:  # a line cut by the interruption
                    continue
                results[entry["index"]] = entry
    return results


def run_chunk(args, seeds, chunk):
    """Makes the mutants of `chunk`, runs them through the target, returns {index: (outcome,
    message)} and the mutants made; the caller records and removes them."""
    made = {i: make_mutant(seeds, i, args.out) for i in chunk}
    if args.target == "hcsmooth":
        def one(i):
            path, seed, _ = made[i]
            scratch = os.path.join(args.out, "mutants", "out%06d.vtu" % i)
            outcome = run_hcsmooth(args.binary, path, seed["cad"], seed["format"], args.timeout,
                                   scratch)
            if os.path.exists(scratch):
                os.remove(scratch)
            return i, outcome
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            return dict(pool.map(one, chunk)), made
    child = os.path.join(HERE, "fuzz_child.py")
    if args.target == "pvpython":
        command = ["pvpython", "--force-offscreen-rendering", child, "paraview"]
    else:
        command = ["/usr/bin/python3", child, "gmsh"]
    env = dict(os.environ, HCS_PLUGIN=args.plugin or "")
    items = [(i, made[i][0], made[i][1]["cad"], made[i][1]["format"]) for i in chunk]
    batches = [items[k::args.jobs] for k in range(args.jobs)]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for part in pool.map(lambda b: run_batch(command, b, args.timeout, env), batches):
            results.update(part)
    # A child runs many mutants: a heap corrupted by one may only crash a later one. Every crash
    # is run again alone in a fresh child; one that does not crash alone is kept as a crash but
    # marked, and its predecessors in the batch are the suspects.
    for item in items:
        outcome, message = results[item[0]]
        if outcome.startswith("crash"):
            alone = run_batch(command, [item], args.timeout, env)[item[0]][0]
            if not alone.startswith("crash"):
                results[item[0]] = (outcome + ":not-alone", message)
    return results, made


def campaign(args):
    with open(os.path.join(args.seeds, "seeds.json")) as f:
        seeds = json.load(f)
    if args.kinds != "all":
        seeds = [s for s in seeds if s["format"].startswith(args.kinds)]
    os.makedirs(os.path.join(args.out, "mutants"), exist_ok=True)
    os.makedirs(os.path.join(args.out, "kept"), exist_ok=True)
    log = os.path.join(args.out, "results.jsonl")
    results = load_results(log)
    todo = [i for i in range(args.start, args.start + args.count) if i not in results]
    started = time.time()
    with open(log, "a") as out:
        for k in range(0, len(todo), args.chunk):
            part, made = run_chunk(args, seeds, todo[k:k + args.chunk])
            for i in sorted(part):
                path, seed, what = made[i]
                outcome, message = part[i]
                if outcome.startswith("crash") or outcome in ("hang", "silent-failure"):
                    shutil.copy(path, os.path.join(args.out, "kept", os.path.basename(path)))
                results[i] = {"index": i, "outcome": outcome, "message": message,
                              "format": seed["format"], "seed": seed["file"],
                              "cad": seed["cad"], "mutation": what,
                              "file": os.path.basename(path)}
                out.write(json.dumps(results[i]) + "\n")
            out.flush()
            for path, _, _ in made.values():
                os.remove(path)
            if not args.quiet_progress:
                print("%d/%d mutants, %.0f s" % (k + len(part), len(todo),
                                                  time.time() - started), flush=True)
    chosen = {i: results[i] for i in range(args.start, args.start + args.count) if i in results}
    return report(args, chosen, time.time() - started)


def report(args, results, seconds):
    tally = collections.Counter()
    by_format = collections.defaultdict(collections.Counter)
    bad = []
    reasons = collections.Counter()
    for i, entry in sorted(results.items()):
        outcome, message = entry["outcome"], entry["message"]
        tally[outcome] += 1
        # The kind of message, without its numbers, file names and positions.
        reasons[re.sub(r"'[^']*'|[0-9]+", "#", message)[:110]] += 1
        by_format[entry["format"]][outcome] += 1
        if outcome.startswith("crash") or outcome in ("hang", "silent-failure"):
            bad.append(dict(entry, file=os.path.join(args.out, "kept", entry["file"])))
    summary = {"target": args.target, "mutants": len(results),
               "seconds_this_run": round(seconds), "outcomes": dict(tally),
               "by_format": {k: dict(v) for k, v in sorted(by_format.items())},
               "messages": dict(reasons.most_common(60)), "bad": bad}
    with open(os.path.join(args.out, "tally.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print("target %s: %d mutants (%d s in this run)" % (args.target, len(results), seconds))
    kinds = sorted(tally)
    print("| format | " + " | ".join(kinds) + " |")
    print("|---|" + "---|" * len(kinds))
    for fmt, counts in sorted(by_format.items()):
        print("| %s | " % fmt + " | ".join(str(counts.get(k, 0)) for k in kinds) + " |")
    print("| all | " + " | ".join(str(tally[k]) for k in kinds) + " |")
    for entry in bad[:20]:
        print("  %(outcome)s #%(index)d %(mutation)s: %(message)s" % entry)
    return 1 if bad else 0


# ---- replay ---------------------------------------------------------------------------------
def replay(args):
    """Runs every .msh / .vtu of a directory once through the target and prints its outcome:
    e.g. the regression set Testing/Data/msh_crashers through libgmsh alone and through
    hcsmooth."""
    files = sorted(f for f in os.listdir(args.replay) if f.endswith((".msh", ".vtu")))
    items = [(k, os.path.join(args.replay, f), args.cad, "vtu" if f.endswith(".vtu") else "msh")
             for k, f in enumerate(files)]
    os.makedirs(args.out, exist_ok=True)
    if args.target == "hcsmooth":
        scratch = os.path.join(args.out, "replay.vtu")
        results = {k: run_hcsmooth(args.binary, path, cad, kind, args.timeout, scratch)
                   for k, path, cad, kind in items}
    else:
        child = os.path.join(HERE, "fuzz_child.py")
        command = (["pvpython", "--force-offscreen-rendering", child, "paraview"]
                   if args.target == "pvpython" else ["/usr/bin/python3", child, "gmsh"])
        env = dict(os.environ, HCS_PLUGIN=args.plugin or "")
        # One process per input: heap corruption may surface only at exit.
        results = {}
        for item in items:
            results.update(run_batch(command, [item], args.timeout, env))
    for k, f in enumerate(files):
        print("%-40s %-16s %s" % (f, results[k][0], results[k][1][:150]))
    return 0


# ---- minimizer ------------------------------------------------------------------------------
def minimize(args):
    with open(args.minimize, "rb") as f:
        data = f.read()
    kind = "vtu" if args.minimize.endswith(".vtu") else "msh"
    scratch_dir = os.path.join(args.out, "minimize")
    os.makedirs(scratch_dir, exist_ok=True)
    probe = os.path.join(scratch_dir, "probe" + os.path.splitext(args.minimize)[1])

    def outcome(candidate):
        with open(probe, "wb") as f:
            f.write(candidate)
        if args.target == "hcsmooth":
            return run_hcsmooth(args.binary, probe, args.cad, kind, args.timeout,
                                os.path.join(scratch_dir, "out.vtu"))[0]
        child = os.path.join(HERE, "fuzz_child.py")
        command = (["pvpython", "--force-offscreen-rendering", child, "paraview"]
                   if args.target == "pvpython" else ["/usr/bin/python3", child, "gmsh"])
        env = dict(os.environ, HCS_PLUGIN=args.plugin or "")
        return run_batch(command, [(0, probe, args.cad, kind)], args.timeout, env)[0][0]

    target = outcome(data)
    print("outcome to keep:", target)
    if not (target.startswith("crash") or target == "hang"):
        return 1
    probes = [0]

    def keeps(candidate):
        probes[0] += 1
        return probes[0] <= args.budget and outcome(candidate) == target

    # ddmin-style: drop chunks of lines, then of tokens (white space kept with its token), while
    # the outcome stays the same and the probe budget lasts.
    for unit in ("lines", "tokens"):
        parts = (data.split(b"\n") if unit == "lines" else re.findall(rb"\s*\S+|\s+$", data))
        join = (lambda p: b"\n".join(p)) if unit == "lines" else (lambda p: b"".join(p))
        chunk = max(1, len(parts) // 2)
        while chunk >= 1:
            i = 0
            while i < len(parts):
                candidate = parts[:i] + parts[i + chunk:]
                if candidate and keeps(join(candidate)):
                    parts = candidate
                else:
                    i += chunk
            chunk //= 2
        data = join(parts)
        print("after %s: %d bytes, %d probes" % (unit, len(data), probes[0]))
    result = os.path.join(args.out, "minimized" + os.path.splitext(args.minimize)[1])
    with open(result, "wb") as f:
        f.write(data)
    print("minimized input:", result)
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds")
    parser.add_argument("--out", required=True)
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--start", type=int, default=0)
    parser.add_argument("--target", choices=["hcsmooth", "pvpython", "gmsh"], default="hcsmooth")
    parser.add_argument("--binary", help="hcsmooth executable")
    parser.add_argument("--fork-server", help="hcsmoothForkServer executable: run hcsmooth's "
                        "main() in a child forked per mutant (same code, no start-up cost)")
    parser.add_argument("--plugin", help="the ParaView plugin .so (pvpython target)")
    parser.add_argument("--kinds", default="all", help="msh, vtu or all seeds")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60)
    parser.add_argument("--chunk", type=int, default=100,
                        help="mutants made, run and recorded together")
    parser.add_argument("--quiet-progress", action="store_true")
    parser.add_argument("--memory-limit", type=float, default=4,
                        help="GiB of address space per child (0: none, for sanitizer builds)")
    parser.add_argument("--minimize", help="shrink this crashing input")
    parser.add_argument("--replay", help="run every input of this directory once")
    parser.add_argument("--cad", help="CAD file for --minimize and --replay")
    parser.add_argument("--budget", type=int, default=1500, help="--minimize: most probes")
    args = parser.parse_args()
    MEMORY_LIMIT[0] = int(args.memory_limit * (1 << 30))
    FORK_SERVER[0] = args.fork_server
    if args.replay:
        sys.exit(replay(args))
    sys.exit(minimize(args) if args.minimize else campaign(args))


if __name__ == "__main__":
    main()
