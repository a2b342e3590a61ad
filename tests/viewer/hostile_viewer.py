#!/usr/bin/env python3
"""Attacks on `fieldray view` (docs/design.md §11 "Every request is hostile"), each with the
refusal it must get. Starts the real server on 127.0.0.1 (port 0) over the bundled analytic
scene, sends bounded traffic with raw sockets (so every header is exactly as an attacker
would send it) and stops it. Usage: hostile_viewer.py FIELDRAY_BINARY SOURCE_DIR
"""
import os
import random
import re
import signal
import socket
import subprocess
import sys
import time

BINARY, SOURCE = sys.argv[1], sys.argv[2]
SCENE = os.path.join(SOURCE, "scenes", "two-charges.json")
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


class Viewer:
    def __init__(self, quiet=True):
        self.proc = subprocess.Popen([BINARY, "view", SCENE, "--port", "0"] + (["-q"] if quiet else []),
                                     stderr=subprocess.PIPE, text=True, errors="replace")
        line = self.proc.stderr.readline()
        m = re.search(r"at http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})", line)
        if not m:
            raise SystemExit("viewer did not start: " + line)
        self.port, self.token = int(m.group(1)), m.group(2)
        self.host = f"127.0.0.1:{self.port}"

    def rss_kib(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))

    def cpu_seconds(self):
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def stop(self):
        self.proc.send_signal(signal.SIGINT)
        return self.proc.wait(timeout=10)


def request(v, method, path, body=b"", headers=None, host=None, token=True, timeout=30):
    """Sends one request; returns (status, body bytes), or (None, b"") when the server closed."""
    h = {"Host": host or v.host, "Connection": "close"}
    if token:
        h["X-Fieldray-Token"] = v.token
    if body or method == "POST":
        h["Content-Length"] = str(len(body))
    h.update(headers or {})
    head = f"{method} {path} HTTP/1.1\r\n" + "".join(f"{k}: {x}\r\n" for k, x in h.items() if x is not None)
    return exchange(v, head.encode() + b"\r\n" + body, timeout)


def exchange(v, data, timeout=30):
    with socket.create_connection(("127.0.0.1", v.port), timeout=timeout) as s:
        try:
            s.sendall(data)
        except (BrokenPipeError, ConnectionResetError):
            pass
        reply = b""
        try:
            while chunk := s.recv(65536):
                reply += chunk
        except (ConnectionResetError, socket.timeout):
            pass
    if not reply.startswith(b"HTTP/1."):
        return None, b""
    head, _, rest = reply.partition(b"\r\n\r\n")
    return int(head.split()[1]), rest


def patch_body(patch_json):
    return ('{"patch":' + patch_json + "}").encode()


v = Viewer()
try:
    # The page itself works: info and a small render, with the token and our own Host.
    status, _ = request(v, "GET", "/api/info")
    check(status == 200, "GET /api/info with the token and Host 127.0.0.1:PORT is served")
    status, _ = request(v, "GET", "/api/info", host=f"localhost:{v.port}")
    check(status == 200, "Host localhost:PORT is served")
    status, _ = request(v, "POST", "/api/render", patch_body('{"image":{"width":32,"height":32}}'))
    check(status == 200, "a small render is served")

    # DNS rebinding: the attacker's own name in Host.
    for path in ("/api/info", "/", "/api/export?format=json"):
        method = "POST" if "export" in path else "GET"
        status, _ = request(v, method, path, host="attacker.example")
        check(status == 403, f"Host: attacker.example is refused on {path} ({status})")
    status, _ = request(v, "GET", "/api/info", host="127.0.0.1:1")
    check(status == 403, "a Host with another port is refused")
    # A cross-origin POST (a text/plain form needs no preflight), with and without the token.
    for token in (True, False):
        status, _ = request(v, "POST", "/api/render", patch_body("{}"), token=token,
                            headers={"Origin": "http://evil.example", "Content-Type": "text/plain"})
        check(status == 403, f"Origin http://evil.example is refused (token sent: {token})")
    status, _ = request(v, "POST", "/api/render", patch_body("{}"), headers={"Origin": "null"})
    check(status == 403, "Origin null (a sandboxed frame) is refused")
    status, _ = request(v, "POST", "/api/render", patch_body('{"image":{"width":8,"height":8}}'),
                        headers={"Origin": f"http://127.0.0.1:{v.port}"})
    check(status == 200, "the server's own Origin is served")
    # No token, a wrong token: the API refuses; the page's static files need none.
    status, _ = request(v, "GET", "/api/info", token=False)
    check(status == 403, "GET /api/info without the token is refused")
    status, _ = request(v, "GET", "/api/info", headers={"X-Fieldray-Token": "0" * 32})
    check(status == 403, "a wrong token is refused")
    status, body = request(v, "GET", "/", token=False)
    check(status == 200 and b"<html" in body.lower(), "the page itself needs no token")

    # Bodies: one limit however framed. A chunked POST of 64 MiB is cut off at 1 MiB.
    rss0 = v.rss_kib()
    with socket.create_connection(("127.0.0.1", v.port), timeout=30) as s:
        s.sendall((f"POST /api/render HTTP/1.1\r\nHost: {v.host}\r\nX-Fieldray-Token: {v.token}\r\n"
                   "Transfer-Encoding: chunked\r\n\r\n").encode())
        chunk = b"%x\r\n" % 65536 + b" " * 65536 + b"\r\n"
        sent = 0
        try:
            for _ in range(1024):
                s.sendall(chunk)
                sent += 65536
        except (BrokenPipeError, ConnectionResetError, socket.timeout):
            pass
    check(sent < 8 << 20, f"a chunked body is cut off near the 1 MiB limit (sent {sent >> 10} KiB)")
    check(v.rss_kib() - rss0 < 32 * 1024, f"and the server's memory stays (+{(v.rss_kib() - rss0) >> 10} MiB)")
    status, _ = request(v, "POST", "/api/render", b"x" * (2 << 20))
    check(status in (413, None), f"a 2 MiB body with Content-Length is refused ({status})")
    status, _ = request(v, "POST", "/api/render", b"", headers={"Content-Length": "99999999999999999999"})
    check(status == 413, "an absurd Content-Length is refused")

    # Multi-range: no amplification (ranges are not served).
    status, full = request(v, "GET", "/viewer.js", token=False)
    status, ranged = request(v, "GET", "/viewer.js", token=False,
                             headers={"Range": "bytes=" + ",".join(["0-"] * 2700)})
    check(len(ranged) <= len(full), f"a 2700-part Range answers {len(ranged)} bytes, not more than the file ({len(full)})")

    # Ill-formed UTF-8 in a body: 400, not 500.
    status, body = request(v, "POST", "/api/render", b'{"patch":{"mode":"\xff\xfe"}}')
    check(status == 400, f"ill-formed UTF-8 in a body is 400 ({status})")
    status, body = request(v, "POST", "/api/render", b'{"patch":{"\xc3":1}}')
    check(status == 400, f"an ill-formed UTF-8 key is 400 ({status})")

    # Geometry that cannot be traced: 400, and the server lives.
    for patch in ('{"camera":{"projection":"orthographic","eye":[0,0,3],"target":[0,0,0],"height":1e300}}',
                  '{"camera":{"eye":[0,0,1e19],"target":[0,0,0]}}',
                  '{"camera":{"eye":[1e308,0,0],"target":[-1e308,0,0]}}',
                  '{"clip":[{"point":[0,0,0],"normal":[1e308,0,0]}]}'):
        status, body = request(v, "POST", "/api/render", patch_body(patch))
        check(status in (400, 200) and v.proc.poll() is None, f"{patch[:60]}… answers {status} and the server lives")
        if "clip" not in patch:
            check(status == 400, "  (refused)")

    # Work one request may ask for: bounded.
    status, body = request(v, "POST", "/api/export?format=png",
                           patch_body('{"image":{"width":4096,"height":4096},"model":{"step":1e-4}}'))
    check(status == 400 and b"samples" in body, f"a 4096² export at step 1e-4 is refused ({status})")
    lights = ",".join(['{"direction":[0,0,1]}'] * 25000)
    status, _ = request(v, "POST", "/api/render", patch_body('{"lights":[' + lights + "]}"))
    check(status == 400, f"25,000 lights are refused ({status})")
    knots = ",".join(f"[{i},{(i % 2) * 0.5}]" for i in range(40000))
    status, _ = request(v, "POST", "/api/render", patch_body('{"field":{"transfer":[' + knots + "]}}"))
    check(status == 400, f"40,000 transfer knots are refused ({status})")

    # Exports in parallel: one at a time, the others told to come back (429, Retry-After).
    import threading
    results = []
    # Long enough to overlap the other five (started 50 ms apart), short enough under the
    # sanitizers on a loaded machine (700² at step 0.1 once passed its 60 s timeout there).
    medium = patch_body('{"image":{"width":500,"height":500},"model":{"step":0.15}}')

    def export_one():
        results.append(request(v, "POST", "/api/export?format=exr", medium, timeout=180)[0])

    threads = [threading.Thread(target=export_one) for _ in range(6)]
    for t in threads:
        t.start()
        time.sleep(0.05)
    for t in threads:
        t.join()
    check(results.count(200) >= 1 and results.count(429) >= 1 and
          results.count(200) + results.count(429) == 6,
          f"six exports at once: one runs, the others get 429 ({sorted(results, key=str)})")
    status, _ = request(v, "POST", "/api/export?format=png", patch_body('{"image":{"width":32,"height":32}}'))
    check(status == 200, f"after them an export is served again ({status})")
    status, _ = request(v, "POST", "/api/render", patch_body('{"image":{"width":32,"height":32}}'))
    check(status == 200, f"a render is served beside exports ({status})")

    # A client that leaves: its render stops.
    big = patch_body('{"image":{"width":1400,"height":1400},"model":{"step":0.05}}')
    s = socket.create_connection(("127.0.0.1", v.port))
    s.sendall((f"POST /api/export?format=png HTTP/1.1\r\nHost: {v.host}\r\nX-Fieldray-Token: {v.token}\r\n"
               f"Content-Length: {len(big)}\r\n\r\n").encode() + big)
    rendering = False
    for _ in range(10):  # a loaded machine (ctest -j) gives the server less of a core
        busy0 = v.cpu_seconds()
        time.sleep(0.5)
        rendering = v.cpu_seconds() - busy0 > 0.2
        if rendering:
            break
    check(rendering, "the large export is rendering")
    s.close()
    # The render (minutes of CPU) must stop within a few tiles; under a loaded machine (ctest
    # -j) a tile takes longer, so wait for the first quiet half second, up to 5 s.
    closed_at, idle_after = time.monotonic(), None
    while time.monotonic() - closed_at < 5:
        busy0 = v.cpu_seconds()
        time.sleep(0.5)
        if v.cpu_seconds() - busy0 < 0.1:
            idle_after = time.monotonic() - closed_at
            break
    check(idle_after is not None, f"it stops once its client has left (idle within {idle_after} s)")

    # Slow clients: sixteen that trickle their headers do not block the page.
    slow = []
    for _ in range(16):
        c = socket.create_connection(("127.0.0.1", v.port))
        c.sendall(b"GET /api/info HTTP/1.1\r\nHost: " + v.host.encode() + b"\r\nX-Slow: ")
        slow.append(c)
    t0 = time.monotonic()
    status, _ = request(v, "GET", "/api/info", timeout=5)
    check(status == 200 and time.monotonic() - t0 < 2, f"with 16 slow clients a request is answered in {time.monotonic() - t0:.2f} s")
    # They are cut off at the request deadline (10 s) however they trickle.
    deadline = time.monotonic() + 14
    for c in slow:
        c.settimeout(1)
    closed = 0
    while time.monotonic() < deadline and closed < len(slow):
        for c in slow:
            if c.fileno() < 0:
                continue
            try:
                c.sendall(b"a")
                if c.recv(1, socket.MSG_DONTWAIT) == b"":
                    c.close()
                    closed += 1
            except BlockingIOError:
                pass
            except OSError:
                c.close()
                closed += 1
        time.sleep(0.5)
    check(closed == len(slow), f"the trickling clients are cut off at the deadline ({closed} of {len(slow)})")
    for c in slow:
        c.close()

    # Random requests: every answer is a status (or a refusal to talk), the server survives.
    rng = random.Random(20261220)
    pieces = [b"{", b"}", b"[", b"]", b'"patch"', b":", b",", b'"camera"', b'"eye"', b"1e308", b"-0",
              b'"mode"', b'"slice"', b'"image"', b'"width"', b"4096", b"\xff", b"\x00", b"null", b'"field"']
    for i in range(300):
        method = rng.choice(["GET", "POST", "PUT", "DELETE", "OPTIONS", "HEAD", "G\x01T"])
        path = rng.choice(["/", "/api/info", "/api/render", "/api/export?format=png", "/api/export?format=exr",
                           "/api/export?format=json", "/api/export?format=../../x", "/%00", "/" + "a" * 3000,
                           "/api/render?token=" + v.token])
        body = b"".join(rng.choice(pieces) for _ in range(rng.randrange(0, 40)))
        headers = {}
        if rng.random() < 0.3:
            headers["Transfer-Encoding"] = rng.choice(["chunked", "gzip", "x"])
        if rng.random() < 0.2:
            headers["Content-Length"] = rng.choice(["-1", "abc", "0", "18446744073709551616"])
        status, _ = request(v, method, path, body, headers=headers, timeout=10)
        if v.proc.poll() is not None:
            break
    check(v.proc.poll() is None, "300 random requests: the server lives")
    status, _ = request(v, "GET", "/api/info")
    check(status == 200, "and answers")

    # SIGTERM with an export in flight: the server exits within seconds.
    s = socket.create_connection(("127.0.0.1", v.port))
    s.sendall((f"POST /api/export?format=png HTTP/1.1\r\nHost: {v.host}\r\nX-Fieldray-Token: {v.token}\r\n"
               f"Content-Length: {len(big)}\r\n\r\n").encode() + big)
    time.sleep(1.0)
    t0 = time.monotonic()
    v.proc.send_signal(signal.SIGTERM)
    try:
        code = v.proc.wait(timeout=8)
    except subprocess.TimeoutExpired:
        code = None
    check(code == 0 and time.monotonic() - t0 < 6, f"SIGTERM during an export exits ({code}) in {time.monotonic() - t0:.2f} s")
    s.close()
finally:
    if v.proc.poll() is None:
        v.proc.kill()
        v.proc.wait()

# The terminal log: a page may send any path (no token needed for a 403 or a 404); what it
# controls is escaped, and refusals are logged once, so no page writes escape sequences, a
# clear-screen or a forged "viewer stopped" line to the user's terminal.
logged = Viewer(quiet=False)
try:
    for path in ["/%1b]0;pwned%07", "/%1b[2J%1b[H", "/x%0d%0afieldray: viewer stopped%0a",
                 "/%c2%9b31m", "/api/render%1b[5m"]:
        for _ in range(3):
            request(logged, "GET", path, token=False)
    request(logged, "GET", "/%1b[2Jnot-found")
finally:
    logged.stop()
log = logged.proc.stderr.read()
check(not any(c in log for c in "\x1b\x07\r\x9b"), "the request log holds no control character")
check(log.count("fieldray: viewer stopped") == 1, "no forged line: 'viewer stopped' is logged once")
check(log.count(" -> 40") == 1, f"refusals are logged once: {log.count(' -> 40')}")
check("\\x1b" in log, "an escape in a path is shown as \\x1b")

leftovers = [n for n in os.listdir("/tmp") if n.startswith(f"fieldray-view-{v.proc.pid}-")]
check(not leftovers, "no export file under the shared /tmp by the old predictable name")
if failures:
    print(f"{len(failures)} failed", file=sys.stderr)
    sys.exit(1)
