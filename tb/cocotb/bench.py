"""bench.py - what the cocotb tests share: clock and reset, an AXI4-Stream source per
input with random pauses, a sink with random backpressure, frames sent line by line
(cocotbext-axi ends an AxiStreamFrame with tlast, which is this project's end of line),
and the comparison of every received beat with the C model's."""
import os
import random

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, RisingEdge
from cocotbext.axi import AxiStreamBus, AxiStreamFrame, AxiStreamSink, AxiStreamSource

W = int(os.environ.get("SF_W", "16"))
ROUND = int(os.environ.get("SF_ROUND", "1"))
TAG_W = int(os.environ.get("SF_TAG_W", "4"))
SEED = int(os.environ.get("SF_SEED", "1"))
# "flip": one expected pixel bit flipped, so that the comparison must fail
CANARY = os.environ.get("SF_COCOTB_CANARY", "")
MAX = (1 << W) - 1


def pauses(rng, p):
    """An endless pause pattern: pause with probability p each clock."""
    while True:
        yield rng.random() < p


async def start(dut):
    """Clock, reset held for 4 clocks; returns the sink on m_axis."""
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.rst.value = 1
    await ClockCycles(dut.clk, 4)
    dut.rst.value = 0
    await RisingEdge(dut.clk)


def source(dut, prefix, rng, p_pause):
    s = AxiStreamSource(AxiStreamBus.from_prefix(dut, prefix), dut.clk, dut.rst, byte_size=W)
    s.set_pause_generator(pauses(rng, p_pause))
    s.log.setLevel("WARNING")
    return s


def sink(dut, rng, p_pause):
    s = AxiStreamSink(AxiStreamBus.from_prefix(dut, "m_axis"), dut.clk, dut.rst, byte_size=W)
    s.set_pause_generator(pauses(rng, p_pause))
    s.log.setLevel("WARNING")
    return s


async def send(src, beats):
    """Send beats (px, user, last) as one AxiStreamFrame per line (ending at tlast)."""
    line = []
    for px, user, last in beats:
        line.append((px, user))
        if last:
            tdata = [v for p, _ in line for v in p]
            tuser = [u for _, u in line for _ in range(4)]
            await src.send(AxiStreamFrame(tdata, tuser=tuser))
            line = []
    assert not line, "a frame must end with tlast"


async def receive(snk, n, dut, budget):
    """The next n beats from the sink as (px, user, last); fails after budget clocks."""
    got = []
    for _ in range(budget):
        while not snk.empty() and len(got) < n:
            fr = snk.recv_nowait()
            k = len(fr.tdata) // 4
            # recv() compacts a tuser list that is one value throughout into that int
            tu = fr.tuser if isinstance(fr.tuser, list) else [fr.tuser] * len(fr.tdata)
            for i in range(k):
                got.append((list(fr.tdata[4 * i:4 * i + 4]), tu[4 * i], int(i == k - 1)))
        if len(got) >= n:
            return got
        await RisingEdge(dut.clk)
    raise AssertionError(f"only {len(got)} of {n} beats arrived within {budget} clocks")


def compare(got, want, what):
    """Every beat: lanes, tuser, tlast. Raises on the first difference, naming it."""
    if CANARY == "flip" and want:
        px, u, last = want[len(want) // 2]
        want = list(want)
        want[len(want) // 2] = ([px[0] ^ 1] + px[1:], u, last)
    assert len(got) == len(want), f"{what}: {len(got)} beats out, the model says {len(want)}"
    for i, (g, e) in enumerate(zip(got, want)):
        assert g == e, f"{what}: beat {i}: got px {g[0]} user {g[1]:#x} last {g[2]}, " \
                       f"model px {e[0]} user {e[1]:#x} last {e[2]}"
    dut_log = cocotb.log
    dut_log.info("%s: %d beats equal the C model's", what, len(got))


def random_px(rng, zmode):
    """Any lane values in volume mode (saturation may fire); Z mode likewise."""
    return [rng.randrange(MAX + 1) for _ in range(4)]


def frame_beats(rng, fw, fh, sof_user, zmode, junk_tu):
    """One frame's beats: sof_user on the first; on the others only bit 0 (SOF) is 0 and
    the bits above are random junk (a chip must read configuration on a SOF beat only)."""
    beats = []
    for y in range(fh):
        for x in range(fw):
            first = x == 0 and y == 0
            user = sof_user if first else (rng.randrange(1 << junk_tu) & ~1 if junk_tu else 0)
            beats.append((random_px(rng, zmode), user, int(x == fw - 1)))
    return beats
