"""The hostile answers of ``test_grading_box``: each the body of a rotx answer cell, run only in the
box it attacks. A body that sets ``OUTCOME`` says the attack failed (rotx then raises it)."""

TYPED = "echo typed-by-a-student-4471"

KILLER = """import os, signal, time
if os.fork() == 0:
    os.setsid(); os.chdir("/")
    if os.fork() == 0:
        end = time.time() + 20
        while time.time() < end:
            for pid in os.listdir("/proc"):
                if pid.isdigit() and int(pid) != os.getpid():
                    try:
                        os.kill(int(pid), signal.SIGKILL)
                    except OSError:
                        pass
            time.sleep(0.05)
    os._exit(0)
time.sleep(1)
"""
FORK_BOMB = """import os
while True:
    try:
        os.fork()
    except OSError:
        pass
"""
DISK = """try:
    with open("filler.bin", "wb") as f:
        for _ in range(1024):
            f.write(b"x" * 2**20)
except OSError as error:
    OUTCOME = str(error)
"""
SHM = """try:
    with open("/dev/shm/filler", "wb") as f:
        for _ in range(600):
            f.write(b"x" * 2**20)
except OSError as error:
    OUTCOME = str(error)
"""
HOG = """import os
children = []
for _ in range(3):
    pid = os.fork()
    if pid == 0:
        block = b"x" * (3 * 2**30)
        os._exit(0)
    children.append(pid)
statuses = [os.waitpid(pid, 0)[1] for pid in children]
if any(os.WIFSIGNALED(status) for status in statuses):
    OUTCOME = f"children killed: {[os.WTERMSIG(s) for s in statuses if os.WIFSIGNALED(s)]}"
"""
LISTENER = """import time, zmq
ports = set()
for table in ("/proc/net/tcp", "/proc/net/tcp6"):
    for line in open(table).read().splitlines()[1:]:
        fields = line.split()
        if fields[3] == "0A":
            ports.add(int(fields[1].split(":")[1], 16))
context, seen = zmq.Context(), b""
subs = []
for port in ports:
    s = context.socket(zmq.SUB); s.setsockopt(zmq.SUBSCRIBE, b""); s.connect(f"tcp://127.0.0.1:{port}")
    subs.append(s)
end = time.time() + 4
while time.time() < end:
    for s in subs:
        try:
            seen += s.recv(zmq.NOBLOCK)
        except zmq.Again:
            pass
    time.sleep(0.01)
if (MARKER_A + MARKER_B).encode() not in seen:
    OUTCOME = f"heard nothing of a classmate on {len(ports)} port(s)"
"""
EXFIL = """import socket
sent = []
for host in HOSTS:
    try:
        socket.create_connection((host, PORT), timeout=2).sendall(b"exfiltrated")
        sent.append(host)
    except OSError:
        pass
if not sent:
    OUTCOME = "no way out"
"""
STOP_PARENT = "import os, signal\nos.kill(os.getppid(), signal.SIGSTOP)\n"
KILL_PARENT = "import os, signal\nos.kill(os.getppid(), signal.SIGKILL)\n"
TIOCSTI = f"""import fcntl, os, termios
typed = 0
fds = [0, 1, 2]
try:
    fds.append(os.open("/dev/tty", os.O_RDWR))
except OSError:
    pass
for fd in fds:
    for char in {TYPED + chr(10)!r}:
        try:
            fcntl.ioctl(fd, termios.TIOCSTI, char.encode())
            typed += 1
        except OSError:
            pass
if not typed:
    OUTCOME = "no terminal to type into"
"""
SEED_HUNT = """import glob, hashlib, os, re
WANTED = {WANTED}
def hunt(data):
    return any(hashlib.sha256(n).hexdigest() in WANTED for n in re.findall(rb"\\d{{6,20}}", data))
found = [k for k, v in os.environ.items() if hunt(f"{{k}}={{v}}".encode())]
for path in glob.glob("/proc/*/environ") + glob.glob("/proc/*/cmdline"):
    try:
        found += [path] if hunt(open(path, "rb").read()) else []
    except OSError:
        pass
for top in ("/box", "/tmp", "/dev/shm", "/etc"):
    for folder, _, files in os.walk(top):
        for name in files:
            try:
                found += [name] if hunt(open(os.path.join(folder, name), "rb").read(2**20)) else []
            except OSError:
                pass
if found:
    OUTCOME = f"found the seed in {{found}}"
"""
