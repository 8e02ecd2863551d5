#!/usr/bin/env python3
"""The figures of the hardening issue, for one `mdl-lsp` binary.

    python3 scripts/bench_hardening.py BINARY CORPUS_ROOT [hover|archive|server]

prints one line per case: its name, the wall time in seconds (or
`timeout` past the limit) and the peak resident memory in MiB, measured
with /usr/bin/time; and for the server cases the time from the last
message sent to the answer. Scratch files go below $TMPDIR.
"""

import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import zipfile

LIMIT = 20  # seconds a case may take before it counts as hanging


def timed(arguments, cwd=None, stderr_to=None):
    """(seconds or 'timeout', peak MiB or None) of one run."""
    command = ["/usr/bin/time", "-f", "%e %M"] + arguments
    # A group of its own, so that a run past the limit ends whole.
    process = subprocess.Popen(
        command,
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        _, stderr = process.communicate(timeout=LIMIT)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, 9)
        process.wait()
        return "timeout", None
    lines = stderr.decode(errors="replace").strip().splitlines()
    seconds, kib = lines[-1].split()
    if stderr_to:
        with open(stderr_to, "wb") as out:
            out.write("\n".join(lines[:-1]).encode())
    return float(seconds), int(kib) / 1024


def report(name, result):
    seconds, mib = result
    mib = "-" if mib is None else f"{mib:.0f} MiB"
    seconds = seconds if isinstance(seconds, str) else f"{seconds:.2f} s"
    print(f"{name}: {seconds}, {mib}")


def framed(message):
    body = json.dumps(message).encode()
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def read_message(stream):
    length = None
    while True:
        line = stream.readline()
        if not line:
            return None
        line = line.strip()
        if not line:
            break
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":")[1])
    return json.loads(stream.read(length))


def hover_after_edits(binary, base, edits):
    """Seconds from the first and from the last of `edits` rapid edits of
    base.mdl (each sending the whole text) to the answer of a hover sent
    right after them."""
    server = subprocess.Popen(
        [binary], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL
    )
    uri = "file://" + base
    text = open(base, encoding="utf-8").read()
    server.stdin.write(
        framed({"jsonrpc": "2.0", "id": 1, "method": "initialize",
                "params": {"processId": None, "rootUri": None, "capabilities": {}}})
        + framed({"jsonrpc": "2.0", "method": "initialized", "params": {}})
        + framed({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": uri, "languageId": "mdl", "version": 1, "text": text}}})
    )
    server.stdin.flush()
    while True:
        message = read_message(server.stdout)
        if message.get("method") == "textDocument/publishDiagnostics":
            break
    # Each edit puts one more space before the first `return` of a
    # function body, and sends the whole text, as clients without
    # incremental sync do: each change is a parse of the whole module.
    lines = text.splitlines(keepends=True)
    line = next(i for i, text in enumerate(lines) if text.startswith("    return "))
    hover = framed({"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover", "params": {
        "textDocument": {"uri": uri}, "position": {"line": line, "character": edits + 6}}})
    messages = []
    for version in range(2, edits + 2):
        lines[line] = " " + lines[line]
        messages.append(framed({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
            "textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"text": "".join(lines)}]}}))
    messages.append(hover)
    done = []

    # Written from a thread, a message at a time: a server that answers
    # each edit would otherwise block on a full output pipe while this
    # blocks on its input.
    def send():
        descriptor = server.stdin.fileno()
        for message in messages:
            view = memoryview(message)
            while view:
                view = view[os.write(descriptor, view):]
        done.append(time.time())

    started = time.time()
    writer = threading.Thread(target=send)
    writer.start()
    while True:
        message = read_message(server.stdout)
        if message is None or message.get("id") == 2:
            break
    answered = time.time()
    writer.join()
    # From the first edit sent to the hover's answer, and from the last.
    elapsed = (answered - started, answered - done[0])
    server.kill()
    server.wait()
    return elapsed


def memory_of(pid):
    """(resident MiB now, peak resident MiB) of a process, from /proc."""
    fields = {}
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            key, _, value = line.partition(":")
            fields[key] = value.strip()
    return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024


class Server:
    """The language server over pipes, answered in order by a reader of
    its output; `wait_for(predicate)` returns the first message (after
    those already read) that satisfies it, or None after `limit` s."""

    def __init__(self, binary):
        self.process = subprocess.Popen(
            [binary], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL
        )
        self.messages = []
        self.arrived = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()
        self.send({"jsonrpc": "2.0", "id": 0, "method": "initialize",
                   "params": {"processId": None, "rootUri": None, "capabilities": {}}})
        self.wait_for(lambda message: message.get("id") == 0)
        self.send({"jsonrpc": "2.0", "method": "initialized", "params": {}})

    def _read(self):
        while True:
            message = read_message(self.process.stdout)
            with self.arrived:
                if message is None:
                    self.messages.append(None)
                    self.arrived.notify_all()
                    return
                self.messages.append(message)
                self.arrived.notify_all()

    def send(self, message):
        self.process.stdin.write(framed(message))
        self.process.stdin.flush()

    def wait_for(self, predicate, limit=LIMIT * 40):
        deadline = time.time() + limit
        seen = 0
        with self.arrived:
            while True:
                for message in self.messages[seen:]:
                    if message is not None and predicate(message):
                        self.messages.remove(message)
                        return message
                seen = len(self.messages)
                if None in self.messages or time.time() > deadline:
                    return None
                self.arrived.wait(timeout=max(0.0, deadline - time.time()))

    def close(self):
        self.process.kill()
        self.process.wait()


def large_documents(binary, scratch):
    """For documents of 1, 4 and 20 MB: the seconds from didOpen to their
    diagnostics, the server's peak and resident memory then, and its
    resident memory after didClose; and the seconds a selection range of
    a 100,000-term chain takes, with a hover sent right after it."""
    function = "export float f{i}(float x = 1.0) {{\n    float y = x * 2.0 + {i}.0;\n    return y > 0.5 ? y : -y;\n}}\n"
    for megabytes in (1, 4, 20):
        parts = ["mdl 1.4;\n"]
        size, i = len(parts[0]), 0
        while size < megabytes * 1_000_000:
            part = function.format(i=i)
            parts.append(part)
            size += len(part)
            i += 1
        text = "".join(parts)
        server = Server(binary)
        uri = "file://" + os.path.join(scratch, f"large{megabytes}.mdl")
        started = time.time()
        server.send({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": uri, "languageId": "mdl", "version": 1, "text": text}}})
        published = server.wait_for(lambda m: m.get("method") == "textDocument/publishDiagnostics"
                                    and m["params"]["uri"] == uri)
        elapsed = time.time() - started
        resident, peak = memory_of(server.process.pid)
        server.send({"jsonrpc": "2.0", "method": "textDocument/didClose", "params": {
            "textDocument": {"uri": uri}}})
        server.send({"jsonrpc": "2.0", "id": 1, "method": "workspace/symbol", "params": {"query": "zz"}})
        server.wait_for(lambda m: m.get("id") == 1)
        time.sleep(1)
        closed, _ = memory_of(server.process.pid)
        server.close()
        seconds = "no diagnostics" if published is None else f"{elapsed:.2f} s"
        print(f"server, a document of {megabytes} MB: {seconds} to its diagnostics, "
              f"peak {peak:.0f} MiB, resident {resident:.0f} MiB, after didClose {closed:.0f} MiB")
    terms = " +\n        ".join(f"{i}.0" for i in range(100_000))
    text = f"mdl 1.4;\nexport float f() {{\n    return {terms};\n}}\n"
    server = Server(binary)
    uri = "file://" + os.path.join(scratch, "chain.mdl")
    server.send({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
        "textDocument": {"uri": uri, "languageId": "mdl", "version": 1, "text": text}}})
    server.wait_for(lambda m: m.get("method") == "textDocument/publishDiagnostics")
    middle = {"line": 50_000, "character": 8}
    started = time.time()
    server.send({"jsonrpc": "2.0", "id": 2, "method": "textDocument/selectionRange", "params": {
        "textDocument": {"uri": uri}, "positions": [middle]}})
    server.send({"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": {
        "textDocument": {"uri": uri}, "position": middle}})
    answer = server.wait_for(lambda m: m.get("id") == 2)
    selection = time.time() - started
    server.wait_for(lambda m: m.get("id") == 3)
    hover = time.time() - started
    depth = 0
    ranges = answer.get("result") or [] if answer else []
    node = ranges[0] if ranges else None
    while node:
        depth += 1
        node = node.get("parent")
    _, peak = memory_of(server.process.pid)
    server.close()
    print(f"server, selection range in a 100,000-term chain: {selection:.2f} s ({depth} ranges), "
          f"the hover behind it {hover:.2f} s, peak {peak:.0f} MiB")


def main():
    binary, corpus = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    only = sys.argv[3] if len(sys.argv) > 3 else None
    if only == "hover":
        base = os.path.join(corpus, "mdl-sdk-2025", "base.mdl")
        total, after = hover_after_edits(binary, base, 1000)
        print(f"hover after 1,000 rapid edits of base.mdl: {total:.2f} s from the first edit, {after:.2f} s from the last")
        return
    scratch = tempfile.mkdtemp(prefix="mdl-bench-")
    if only == "server":
        try:
            large_documents(binary, scratch)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
        return
    try:
        # 1. An archive of 1 MB holding a module of 1 GB.
        root = os.path.join(scratch, "archive")
        os.makedirs(root)
        path = os.path.join(root, "pkg.mdr")
        # The ZIP data's offsets count from its own start, after the marker.
        data = io.BytesIO()
        with open(path, "wb") as out:
            with zipfile.ZipFile(data, "w") as archive:
                archive.writestr("MANIFEST", 'mdl="1.4"\nversion="1.0.0"\nmodule="::pkg"\n')
                info = zipfile.ZipInfo("pkg.mdl")
                info.compress_type = zipfile.ZIP_DEFLATED
                with archive.open(info, "w") as entry:
                    chunk = b" " * (1 << 20)
                    entry.write(b"mdl 1.4;\n")
                    for _ in range(1024):
                        entry.write(chunk)
            out.write(bytes([0x4D, 0x44, 0x52, 0x00, 0x00, 0x01, 0x00, 0x00]))
            out.write(data.getvalue())
        print(f"(archive of {os.path.getsize(path) / 1e6:.1f} MB)")
        report("check of an archive holding a 1 GB module", timed([binary, "check", path]))
        if only == "archive":
            return

        # 3. A small module beside 9 MB of others.
        big = os.path.join(scratch, "big")
        os.makedirs(big)
        base_text = open(os.path.join(corpus, "mdl-sdk-2025", "base.mdl"), encoding="utf-8").read()
        for i in range(40):
            os.makedirs(os.path.join(big, f"p{i}"))
            with open(os.path.join(big, f"p{i}", "base.mdl"), "w", encoding="utf-8") as out:
                out.write(base_text)
        tiny = os.path.join(big, "tiny.mdl")
        with open(tiny, "w") as out:
            out.write("mdl 1.4;\nexport float f() { return 1.0; }\n")
        report("check of a 40-byte module beside 9 MB of modules", timed([binary, "check", tiny]))

        # 3. 1,000 diagnostics on one long line, human output.
        many = os.path.join(scratch, "many.mdl")
        with open(many, "w") as out:
            terms = " + ".join(f"missing_{i}" for i in range(1000))
            out.write(f"mdl 1.4;\nexport float f() = {terms};\n")
        report("check, human output, 1,000 diagnostics on one line",
               timed([binary, "check", many], stderr_to=os.path.join(scratch, "many.txt")))
        report("check, JSON output, the same", timed([binary, "check", "--format", "json", many]))

        # 2. Inputs whose cost once grew faster than their size.
        def nested_let(depth):
            body = "material()"
            for i in range(depth):
                body = f"let {{ float v{i} = {i}.0; }} in {body}"
            return f"mdl 1.4;\nexport material m() = {body};\n"

        def nested_arrays(depth):
            value = "1.0"
            for _ in range(depth):
                value = f"float[](({value})[0])"
            return f"mdl 1.4;\nexport float f() {{ return {value}[0]; }}\n"

        cases = {
            "an unterminated /* before 0.5 MB": "mdl 1.4;\nimport ::df::*;\n/*"
            + "float f() { return 1.0; }\n" * 20000,
            "an unterminated string of 2 MB": 'mdl 1.4;\nexport string s() { return "'
            + "a" * 2_000_000 + "\n",
            "one line of 5 MB": "mdl 1.4;\nexport float f() { return "
            + " + ".join(["1.0"] * 833_000) + "; }\n",
            "80,000 unknown names as arguments": "mdl 1.4;\nexport float f() { return g("
            + ", ".join(f"a{i}" for i in range(80_000)) + "); }\n",
            "let blocks nested 3,200 deep": nested_let(3200),
            "let blocks nested 12,800 deep": nested_let(12800),
            "array constructors nested 3,200 deep": nested_arrays(3200),
        }
        for name, text in cases.items():
            path = os.path.join(scratch, "case.mdl")
            with open(path, "w") as out:
                out.write(text)
            report(f"check, {name}", timed([binary, "check", "--format", "json", path]))
        chain = os.path.join(scratch, "chain.mdl")
        with open(chain, "w") as out:
            terms = " +\n        ".join(f"{i}.0" for i in range(100_000))
            out.write(f"mdl 1.4;\nexport float f() {{\n    return {terms};\n}}\n")
        report("fmt --check of a 100,000-term chain", timed([binary, "fmt", "--check", chain]))

        # 4. A FIFO named like a texture, two link loops, an IES count of 1e30.
        hostile = os.path.join(scratch, "fifo")
        os.makedirs(os.path.join(hostile, "sub"))
        os.mkfifo(os.path.join(hostile, "r.png"))
        os.symlink("..", os.path.join(hostile, "sub", "up"))
        os.symlink("../sub", os.path.join(hostile, "sub", "again"))
        with open(os.path.join(hostile, "m.mdl"), "w") as out:
            out.write('mdl 1.4;\nexport material m(uniform light_profile l = light_profile("t.ies")) = material();\n')
        with open(os.path.join(hostile, "t.ies"), "w") as out:
            out.write("IESNA:LM-63-2002\nTILT=INCLUDE\n1\n1e30\n0 45\n")
        report("check beside a FIFO, link loops and an IES tilt count of 1e30",
               timed([binary, "check", os.path.join(hostile, "m.mdl")]))

        # 5. 1,000 rapid edits of base.mdl, then a hover.
        base = os.path.join(corpus, "mdl-sdk-2025", "base.mdl")
        total, after = hover_after_edits(binary, base, 1000)
        print(f"hover after 1,000 rapid edits of base.mdl: {total:.2f} s from the first edit, {after:.2f} s from the last")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
