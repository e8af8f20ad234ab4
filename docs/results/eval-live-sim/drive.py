# Drives `seedumi eval run FILE --rig sim` on a pty: Enter, then a label, for each prompt.
import os, pty, sys, time, select
argv = sys.argv[1:]
labels = list(os.environ.get("LABELS", "s"))
pid, fd = pty.fork()
if pid == 0:
    os.execv(argv[0], argv)
buf = b""
while True:
    r, _, _ = select.select([fd], [], [], 0.2)
    if r:
        try:
            d = os.read(fd, 4096)
        except OSError:
            break
        if not d: break
        buf += d; sys.stdout.write(d.decode(errors="replace")); sys.stdout.flush()
    if b"then press Enter" in buf:
        buf = b""; time.sleep(0.2); os.write(fd, b"\n")
    if b"success or failure?" in buf:
        buf = b""; time.sleep(0.2); os.write(fd, (labels.pop(0) if labels else "q").encode())
_, st = os.waitpid(pid, 0)
print("EXIT", os.waitstatus_to_exitcode(st))
