"""test_chip.py - one sf_comp driven by cocotbext-axi sources with random pauses into a
sink with random backpressure; every output beat compared with the C model's
(cmodel/sf_chip.h through sfmodel.py), beats counted, status flags checked."""
import random

import cocotb
from cocotb.triggers import ClockCycles, RisingEdge

import bench
from sfmodel import Chip, tuser

TU = 3 + bench.TAG_W


async def run_case(dut, ports, name, a_beats, b_beats, flags_want, budget):
    """Reset, send both sequences, compare every output beat and the flags."""
    await reset(dut)
    src_a, src_b, snk = ports
    model = Chip(bench.W, bench.ROUND, bench.TAG_W)
    want = model.run(a_beats, b_beats)
    await bench.send(src_a, a_beats)  # queued at once: the sources then run on their own
    await bench.send(src_b, b_beats)
    got = await bench.receive(snk, len(want), dut, budget)
    # every input beat taken (nothing stuck), nothing more comes out
    for _ in range(budget):
        if src_b.idle() and (src_a.idle() or name == "no-sof"):
            break
        await RisingEdge(dut.clk)
    await ClockCycles(dut.clk, 40)
    while not snk.empty():
        fr = snk.recv_nowait()
        got += [None] * (len(fr.tdata) // 4)
    bench.compare(got, want, name)
    flags = (int(dut.stat_sat.value), int(dut.stat_sync_err.value), int(dut.stat_drop.value))
    assert flags == model.flags(), f"{name}: flags (sat, sync_err, drop) {flags}, the model says {model.flags()}"
    if flags_want is not None:
        assert flags[1:] == flags_want, f"{name}: (sync_err, drop) {flags[1:]}, expected {flags_want}"
    # every beat taken (a tuser-less b too: its beats are dropped, not left waiting)
    assert src_b.idle() and (src_a.idle() or name == "no-sof"), f"{name}: an input still holds beats"
    dut._log.info("%s: %d beats in on a, %d on b, %d out, flags %s", name, len(a_beats), len(b_beats), len(got),
                  flags)


async def reset(dut):
    dut.rst.value = 1
    await ClockCycles(dut.clk, 4)
    dut.rst.value = 0
    await RisingEdge(dut.clk)


def frames(rng, count, tag0=0, sof_on_b=True):
    """count frames on both inputs: random sizes from 1x1 to 12x4, each its own mode,
    front bit and tag (counting up); a's and b's pixels random."""
    a, b = [], []
    for k in range(count):
        fw, fh = rng.choice([(1, 1), (2, 2), (3, 1), (4, 3), (12, 4), (7, 2)])
        zmode, front = rng.randrange(2), rng.randrange(2)
        u = tuser(1, zmode, front, tag0 + k, bench.TAG_W)
        a += bench.frame_beats(rng, fw, fh, u, zmode, TU)
        b += bench.frame_beats(rng, fw, fh, u if sof_on_b else 0, zmode, TU if sof_on_b else 0)
    return a, b


@cocotb.test()
async def chip_streams(dut):
    """Back-to-back frames with their own configuration, then the framing faults."""
    rng = random.Random(bench.SEED)
    await bench.start(dut)
    ports = (bench.source(dut, "s_axis_a", rng, 0.3), bench.source(dut, "s_axis_b", rng, 0.3),
             bench.sink(dut, rng, 0.3))
    # 1. frames of many sizes, each with its own mode, front bit and tag
    a, b = frames(rng, 150)
    await run_case(dut, ports, "frames", a, b, (0, 0), 100000)
    # 2. tag skew: b lost its first frame; a's (older) frame 0 is dropped, the rest pair
    a, b = frames(rng, 12)
    first = next(i for i, (_, u, _) in enumerate(b) if i > 0 and u & 1)
    await run_case(dut, ports, "tag-skew", a, b[first:], (1, 1), 20000)
    # 3. b is a tuser-less source: nothing pairs, every b beat is dropped and flagged
    a, b = frames(rng, 3, sof_on_b=False)
    await run_case(dut, ports, "no-sof", a, b, (0, 1), 3000)
