"""mechgen's kernels from Python: a model's shared library (its C ABI) through ctypes, numpy in and out.

    import mechgen
    delta = mechgen.load("prismatic_delta")
    q, status = delta.inverse_kinematics(X)           # X: shape (N, 3), one row per pose
    q, status = delta.inverse_kinematics(X, l=0.22)   # a parameter other than the model's default

Every kernel of the model is an attribute. It takes an array of N rows (or one row) of its
inputs, in the order of `kernel.inputs`, and returns the outputs (N rows in the order of
`kernel.outputs`) and the N statuses. The rows go to the library's batch entry point in one
call: no per-row Python work. A row whose status is not ok is NaN in the outputs (the kernel
leaves it untouched); `errors="raise"` raises MechgenError instead, naming the statuses.

The library is libmechgen_<model>.so (the C ABI and its mechgen_model_info table), looked for
in `path` (a folder or the file), then in $MECHGEN_KERNEL_PATH (folders separated by ':'), then
beside this package where `cmake --install` puts it (<prefix>/lib/mechgen/kernels), then in the
build folder of the checkout this package is in (build/kernels).
"""
import ctypes
import os
from pathlib import Path

import numpy as np

__all__ = ["load", "Model", "Kernel", "MechgenError", "STATUS_NAMES"]

# <mechgen/status.h>
STATUS_NAMES = {0: "ok", 1: "outside_workspace", 2: "singular", 3: "not_converged", 4: "non_finite", 5: "wrong_assembly"}


class MechgenError(RuntimeError):
    """A kernel failed on some rows (errors="raise"), or a library cannot be used."""


_double_p = ctypes.POINTER(ctypes.c_double)
_float_p = ctypes.POINTER(ctypes.c_float)
_int_p = ctypes.POINTER(ctypes.c_int)
_batch_d = ctypes.CFUNCTYPE(ctypes.c_size_t, _double_p, ctypes.c_size_t, _double_p, _double_p, _int_p)
_batch_f = ctypes.CFUNCTYPE(ctypes.c_size_t, _float_p, ctypes.c_size_t, _float_p, _float_p, _int_p)


class _KernelInfo(ctypes.Structure):  # mechgen_kernel_info of <mechgen/c_api.h>
    _fields_ = [("name", ctypes.c_char_p), ("n_in", ctypes.c_int), ("n_out", ctypes.c_int),
                ("input_names", ctypes.POINTER(ctypes.c_char_p)), ("output_names", ctypes.POINTER(ctypes.c_char_p)),
                ("run_d", ctypes.c_void_p), ("run_f", ctypes.c_void_p),
                ("run_batch_d", _batch_d), ("run_batch_f", _batch_f),
                ("n_prepared", ctypes.c_int), ("prepare_d", ctypes.c_void_p), ("prepare_f", ctypes.c_void_p),
                ("run_prepared_d", ctypes.c_void_p), ("run_prepared_f", ctypes.c_void_p)]


class _ModelInfo(ctypes.Structure):  # mechgen_model_info of <mechgen/c_api.h>
    _fields_ = [("name", ctypes.c_char_p), ("model_hash", ctypes.c_char_p), ("n_params", ctypes.c_int),
                ("param_names", ctypes.POINTER(ctypes.c_char_p)), ("param_defaults", _double_p),
                ("n_kernels", ctypes.c_int), ("kernels", ctypes.POINTER(_KernelInfo))]


def _search_folders(path):
    if path is not None:
        yield Path(path)
    for folder in os.environ.get("MECHGEN_KERNEL_PATH", "").split(os.pathsep):
        if folder:
            yield Path(folder)
    here = Path(__file__).resolve().parent
    yield here.parents[2] / "mechgen" / "kernels"  # <prefix>/lib/python3/dist-packages/mechgen
    yield here.parents[1] / "build" / "kernels"  # <checkout>/python/mechgen


def _find_library(name, prefix, path):
    file_name = "lib%s_%s.so" % (prefix, name)
    if path is not None and Path(path).is_file():
        return Path(path)
    tried = []
    for folder in _search_folders(path):
        candidate = folder / file_name
        if candidate.is_file():
            return candidate
        tried.append(str(folder))
    raise MechgenError("no %s in %s (build it, or set MECHGEN_KERNEL_PATH)" % (file_name, ", ".join(tried)))


class Kernel:
    """One kernel: `kernel(states, errors="status", dtype=np.float64, **parameters)`."""

    def __init__(self, model, info):
        self._model = model
        self.name = info.name.decode()
        self.inputs = tuple(info.input_names[i].decode() for i in range(info.n_in))
        self.outputs = tuple(info.output_names[i].decode() for i in range(info.n_out))
        if not info.run_batch_d or not info.run_batch_f:
            raise MechgenError("%s: kernel %s has no batch entry point" % (model.library, self.name))
        self._batch = {np.dtype(np.float64): (info.run_batch_d, _double_p),
                       np.dtype(np.float32): (info.run_batch_f, _float_p)}

    def __repr__(self):
        return "<mechgen kernel %s.%s(%s) -> (%s)>" % (self._model.name, self.name, ", ".join(self.inputs),
                                                     ", ".join(self.outputs))

    def __call__(self, states, errors="status", dtype=np.float64, **parameters):
        dtype = np.dtype(dtype)
        if dtype not in self._batch:
            raise TypeError("dtype must be float64 or float32, not %s" % dtype)
        if errors not in ("status", "raise"):
            raise ValueError('errors must be "status" or "raise", not %r' % (errors,))
        rows = np.ascontiguousarray(states, dtype=dtype)
        single = rows.ndim == 1
        if single:
            rows = rows.reshape(1, -1)
        if rows.ndim != 2 or rows.shape[1] != len(self.inputs):
            raise ValueError("%s takes rows of %d inputs (%s), got an array of shape %s" %
                             (self.name, len(self.inputs), " ".join(self.inputs), np.shape(states)))
        # no parameters given: NULL, the kernels' own defaults (in float, the nearest float of the
        # model's exact value, which rounding the double default could miss by an ulp)
        param = self._model._parameter_array(parameters, dtype) if parameters else None
        n = rows.shape[0]
        out = np.full((n, len(self.outputs)), np.nan, dtype=dtype)
        status = np.zeros(n, dtype=np.intc)
        run, pointer = self._batch[dtype]
        failed = run(None if param is None else param.ctypes.data_as(pointer), n, rows.ctypes.data_as(pointer), out.ctypes.data_as(pointer),
                     status.ctypes.data_as(_int_p))
        if failed and errors == "raise":
            codes, counts = np.unique(status[status != 0], return_counts=True)
            first = int(np.flatnonzero(status)[0])
            raise MechgenError("%s: %d of %d states failed: %s (first: row %d)" % (
                self.name, failed, n,
                ", ".join("%s %d" % (STATUS_NAMES.get(int(c), "unknown"), k) for c, k in zip(codes, counts)), first))
        if single:
            return out[0], int(status[0])
        return out, status


class Model:
    """A generated model's kernels, loaded from its shared library."""

    def __init__(self, library, name, prefix="mechgen"):
        self.library = str(library)
        self._dll = ctypes.CDLL(self.library)
        try:
            info = _ModelInfo.in_dll(self._dll, "%s_%s_model" % (prefix, name))
        except ValueError:
            raise MechgenError("%s has no table %s_%s_model" % (library, prefix, name)) from None
        self.name = info.name.decode()
        self.model_hash = info.model_hash.decode()
        self.parameters = {info.param_names[i].decode(): info.param_defaults[i] for i in range(info.n_params)}
        self.kernels = {}
        for k in range(info.n_kernels):
            kernel = Kernel(self, info.kernels[k])
            self.kernels[kernel.name] = kernel
            setattr(self, kernel.name, kernel)

    def __repr__(self):
        return "<mechgen model %s: %d kernels from %s>" % (self.name, len(self.kernels), self.library)

    def _parameter_array(self, values, dtype):
        unknown = sorted(set(values) - set(self.parameters))
        if unknown:
            raise TypeError("%s has no parameter %s (its parameters: %s)" % (
                self.name, ", ".join(unknown), " ".join(self.parameters)))
        merged = dict(self.parameters, **values)
        return np.array([float(merged[p]) for p in self.parameters], dtype=dtype)


def load(name, path=None, prefix="mechgen"):
    """The model `name`'s kernels, from lib<prefix>_<name>.so (see the module's doc for where)."""
    return Model(_find_library(name, prefix, path), name, prefix)
