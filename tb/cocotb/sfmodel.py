"""sfmodel.py - the project's C model (cmodel/) for the cocotb bench, through ctypes.

The shared library is tb/cocotb/sfpy.c with the cmodel and util sources, built by
tb/cocotb/run.sh; its path comes in SF_PY_LIB. Pixels are lists of four lanes
[R, G, B, T-or-Z]; tuser words are ints (cmodel/sf_chip.h, sf_tuser).
"""
import ctypes
import os

_lib = ctypes.CDLL(os.environ["SF_PY_LIB"])
_u32x4 = ctypes.c_uint32 * 4
_lib.sfpy_chip_new.restype = ctypes.c_void_p
_lib.sfpy_chip_new.argtypes = [ctypes.c_int] * 3
_lib.sfpy_chip_step.restype = ctypes.c_int
_lib.sfpy_chip_step.argtypes = [
    ctypes.c_void_p,
    ctypes.c_int, _u32x4, ctypes.c_uint64, ctypes.c_int,
    ctypes.c_int, _u32x4, ctypes.c_uint64, ctypes.c_int,
    _u32x4, ctypes.POINTER(ctypes.c_uint64), ctypes.POINTER(ctypes.c_int)]
_lib.sfpy_chip_flags.restype = ctypes.c_int
_lib.sfpy_chip_flags.argtypes = [ctypes.c_void_p]
_lib.sfpy_chip_free.argtypes = [ctypes.c_void_p]
_lib.sfpy_tree_new.restype = ctypes.c_void_p
_lib.sfpy_tree_new.argtypes = [ctypes.c_int] * 3
_lib.sfpy_tree_free.argtypes = [ctypes.c_void_p]
_lib.sfpy_tree_shape.argtypes = [ctypes.c_void_p] + [ctypes.POINTER(ctypes.c_int)] * 3
_lib.sfpy_tree_fronts.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_char_p]
_lib.sfpy_tree_leaf_path.restype = ctypes.c_uint64
_lib.sfpy_tree_leaf_path.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p]
_lib.sfpy_tree_pixel.restype = ctypes.c_int
_lib.sfpy_tree_pixel.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint32), ctypes.c_char_p,
                                 ctypes.c_int, ctypes.c_int, ctypes.c_int, _u32x4]

POP_A, POP_B, JOINED = 1, 2, 4


def tuser(sof, zmode, b_front, tag, tag_w, passed=0):
    """A tuser word (sf_tuser): SOF, mode, front bit, tag, bits passed on above."""
    return (sof & 1) | (zmode & 1) << 1 | (b_front & 1) << 2 | (tag % (1 << tag_w)) << 3 | passed << (3 + tag_w)


class Chip:
    """The chip's stream-level model: which beats it joins or drops, and the result."""

    def __init__(self, w, rnd, tag_w):
        self.h = _lib.sfpy_chip_new(w, rnd, tag_w)

    def __del__(self):
        _lib.sfpy_chip_free(self.h)

    def run(self, a_beats, b_beats):
        """All output beats (px, user, last) for the input sequences given, as the chip
        emits them: each beat a tuple (px, user, last)."""
        out, ia, ib = [], 0, 0
        op, ou, ol = _u32x4(), ctypes.c_uint64(), ctypes.c_int()
        zero = _u32x4()
        while True:
            ha, hb = ia < len(a_beats), ib < len(b_beats)
            a = a_beats[ia] if ha else (zero, 0, 0)
            b = b_beats[ib] if hb else (zero, 0, 0)
            r = _lib.sfpy_chip_step(self.h, ha, _u32x4(*a[0]), a[1], a[2], hb, _u32x4(*b[0]), b[1], b[2],
                                    op, ctypes.byref(ou), ctypes.byref(ol))
            if r == 0:
                return out
            if r & JOINED:
                out.append((list(op), ou.value, ol.value))
            ia += bool(r & POP_A)
            ib += bool(r & POP_B)

    def flags(self):
        """(stat_sat, stat_sync_err, stat_drop) after run()."""
        f = _lib.sfpy_chip_flags(self.h)
        return f & 1, f >> 1 & 1, f >> 2 & 1


class Tree:
    """The k-d tree of a block grid (every block kept) and its per-pixel model."""

    def __init__(self, gx, gy, gz):
        self.h = _lib.sfpy_tree_new(gx, gy, gz)
        if not self.h:
            raise ValueError(f"grid {gx}x{gy}x{gz}: no tree")
        n, c, d = ctypes.c_int(), ctypes.c_int(), ctypes.c_int()
        _lib.sfpy_tree_shape(self.h, ctypes.byref(n), ctypes.byref(c), ctypes.byref(d))
        self.nleaves, self.nchips, self.depth = n.value, c.value, d.value

    def __del__(self):
        _lib.sfpy_tree_free(self.h)

    def fronts(self, sx, sy, sz):
        """Each chip's front bit for a parallel view with these direction signs."""
        buf = ctypes.create_string_buffer(max(self.nchips, 1))
        _lib.sfpy_tree_fronts(self.h, sx, sy, sz, buf)
        return buf.raw[:self.nchips]

    def leaf_path(self, leaf, front):
        """The front bits leaf's start-of-frame tuser carries (its parent's first)."""
        return _lib.sfpy_tree_leaf_path(self.h, leaf, front)

    def pixel(self, leaf_px, front, zmode, w, rnd):
        """The root pixel of one pixel per leaf."""
        flat = (ctypes.c_uint32 * (4 * self.nleaves))(*[v for px in leaf_px for v in px])
        out = _u32x4()
        _lib.sfpy_tree_pixel(self.h, flat, front, zmode, w, rnd, out)
        return list(out)
