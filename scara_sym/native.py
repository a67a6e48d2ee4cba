"""The native call path: numpy arrays straight into a compiled Function's C code, no Python layer.

A CasADi buffer call from Python (scara_sym._calls) costs about half a microsecond of interpreter
work around 50 ns of arithmetic: type and shape checks, a copy into the buffer per input, the
evaluation, the finiteness scalar, a copy out. SOURCE is a small C extension (the Python C API
and numpy's) that does the same in one C call: `make(address, mem, in_sizes, out_shapes, work,
fallback, builder, min_points)` returns a callable taking exactly the numpy arguments, which

* for float64 native-order numpy vectors of the input sizes (exact ndarray type, any stride)
  passes their data to the compiled function (strided ones copied first), writes the outputs
  straight into new numpy arrays of `out_shapes` (a float for a shape ()), and returns them
  (a tuple for several);
* for C-contiguous (N, size) float64 arrays with one N >= 1 does the batch: one call of the
  Function's batch kernel (scara_sym.batch_kernel: its arithmetic two points at a time in SIMD
  lanes, the same operations in the same order) when it has one, else N evaluations of the same
  compiled function in a C loop over the points; either writes row k of new (N, ...) arrays, and
  a batch and N single calls give the same bits. The kernel is asked for once, from `builder`
  (Python: it builds the kernel's library, scara_sym.compiled.build_kernel, and returns its
  address, 0 for none) on the first batch of at least `min_points` points;
* reads the finiteness scalar CHECK the evaluated Function returns last (scara_sym._calls.checked:
  sum |x| over every input and output element; summed over a batch's points) and, when it is not
  finite, returns nothing of its own: it calls `fallback` with the same arguments, the Python
  call, which evaluates again, names the non-finite argument and element (or sample) in an
  InputError, or returns the results when the sum only overflowed;
* calls `fallback` for anything else (other types or shapes, lists, subclasses, a batch mixed with
  single vectors, N = 0): the Python call converts, checks and raises the clear errors.

So the checks are the Python path's, in C; the common case costs one C call. The callable keeps
raw pointers to the compiled function: it is made only from a library verified by
scara_sym.compiled (checksum, key), which stays loaded for the life of the process. Work arrays
belong to the callable (not thread-safe: like FastFunction, use one Robot per thread; the GIL is
held throughout).

scara_sym.compiled builds SOURCE with the system C compiler against this Python's and numpy's
headers, caches it under <cache>/compiled/native/ like every library (the key covers the Python
and numpy versions), and falls back to the Python buffer path when that fails (no Python.h, for
example; `robot.backend` says so).
"""
from __future__ import annotations

__all__ = ["SOURCE", "ENTRY", "MAX_IN", "MAX_OUT"]

#: the C function the library exports: returns `make` (ctypes.PyDLL, restype py_object)
ENTRY = "scara_sym_native_make"
#: the most inputs / outputs (CHECK included) a Function may have for the native path
MAX_IN, MAX_OUT = 8, 8

SOURCE = r"""/* scara-sym's native call path (scara_sym.native): numpy arrays straight into a CasADi-generated C function. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <math.h>
#include <string.h>

typedef long long scs_int;  /* casadi_int */
typedef int (*scs_eval)(const double** arg, double** res, scs_int* iw, double* w, int mem);
/* a batch kernel (scara_sym.batch_kernel): N points, arg[i] / res[j] (N, size) C order, CHECK summed into
   *total; returns 0, or 1 having done nothing (N below its chunk) */
typedef int (*scs_kernel)(scs_int N, const double** arg, double** res, double* total);

#define SCS_MAX_IN 8
#define SCS_MAX_OUT 8

typedef struct {
  scs_eval eval;
  scs_kernel kernel;                   /* or NULL: the batch calls eval per point */
  int mem;
  int n_in, n_out;                     /* n_out: the outputs returned; the evaluated Function has one more, CHECK */
  npy_intp in_size[SCS_MAX_IN];
  int out_ndim[SCS_MAX_OUT];
  npy_intp out_dims[SCS_MAX_OUT][3];   /* room for a leading N */
  npy_intp out_size[SCS_MAX_OUT];
  const double** arg; double** res; scs_int* iw; double* w;
  double* strided;                     /* room for inputs copied from strided arrays */
  PyObject* fallback;                  /* the Python call: any other arguments, and every non-finite CHECK */
  PyObject* builder;                   /* or NULL: called once, on the first batch of min_points, for the kernel's address */
  npy_intp min_points;
} scs_fn;

static void scs_free(PyObject* capsule) {
  scs_fn* F = (scs_fn*)PyCapsule_GetPointer(capsule, NULL);
  if (F == NULL) return;
  Py_XDECREF(F->fallback);
  Py_XDECREF(F->builder);
  PyMem_Free(F->arg); PyMem_Free(F->res); PyMem_Free(F->iw); PyMem_Free(F->w); PyMem_Free(F->strided);
  PyMem_Free(F);
}

/* a float64 native-order aligned array of exact type ndarray with ndim dims, else NULL */
static inline PyArrayObject* scs_f64(PyObject* a, int ndim) {
  if (!PyArray_CheckExact(a)) return NULL;
  PyArrayObject* A = (PyArrayObject*)a;
  if (PyArray_TYPE(A) != NPY_DOUBLE || PyArray_NDIM(A) != ndim || !PyArray_ISNOTSWAPPED(A) || !PyArray_ISALIGNED(A))
    return NULL;
  return A;
}

static PyObject* scs_outputs(scs_fn* F, PyObject** outs, npy_intp N, int batch) {
  /* the outputs of one call, or of a batch of N: new arrays (a 0-d output of one call: a float) */
  for (int j = 0; j < F->n_out; ++j) {
    if (batch) {
      npy_intp dims[3]; dims[0] = N;
      for (int k = 0; k < F->out_ndim[j]; ++k) dims[k + 1] = F->out_dims[j][k];
      outs[j] = PyArray_SimpleNew(F->out_ndim[j] + 1, dims, NPY_DOUBLE);
    } else if (F->out_ndim[j] > 0) {
      outs[j] = PyArray_SimpleNew(F->out_ndim[j], F->out_dims[j], NPY_DOUBLE);
    } else {
      outs[j] = NULL;
      continue;
    }
    if (outs[j] == NULL) {
      for (int k = 0; k < j; ++k) Py_XDECREF(outs[k]);
      return NULL;
    }
  }
  return Py_None;
}

static PyObject* scs_result(scs_fn* F, PyObject** outs, const double* scalars) {
  for (int j = 0; j < F->n_out; ++j)
    if (outs[j] == NULL && (outs[j] = PyFloat_FromDouble(scalars[j])) == NULL) {
      for (int k = 0; k < F->n_out; ++k) Py_XDECREF(outs[k]);
      return NULL;
    }
  if (F->n_out == 1) return outs[0];
  PyObject* t = PyTuple_New(F->n_out);
  if (t == NULL) { for (int k = 0; k < F->n_out; ++k) Py_DECREF(outs[k]); return NULL; }
  for (int j = 0; j < F->n_out; ++j) PyTuple_SET_ITEM(t, j, outs[j]);
  return t;
}

static PyObject* scs_fall(scs_fn* F, PyObject* const* args, Py_ssize_t nargs) {
  return PyObject_Vectorcall(F->fallback, args, nargs, NULL);
}

static PyObject* scs_batch(scs_fn* F, PyObject* const* args, Py_ssize_t nargs);

static PyObject* scs_call(PyObject* self, PyObject* const* args, Py_ssize_t nargs) {
  scs_fn* F = (scs_fn*)PyCapsule_GetPointer(self, NULL);
  if (F == NULL) return NULL;
  if (nargs != F->n_in) return scs_fall(F, args, nargs);
  double* strided = F->strided;
  for (int i = 0; i < F->n_in; ++i) {
    PyArrayObject* A = scs_f64(args[i], 1);
    if (A == NULL || PyArray_DIM(A, 0) != F->in_size[i]) {
      if (i == 0 && A == NULL && PyArray_CheckExact(args[0])) return scs_batch(F, args, nargs);
      return scs_fall(F, args, nargs);
    }
    npy_intp s = PyArray_STRIDE(A, 0);
    const char* p = PyArray_BYTES(A);
    if (s == (npy_intp)sizeof(double)) {
      F->arg[i] = (const double*)p;
    } else {
      for (npy_intp k = 0; k < F->in_size[i]; ++k) strided[k] = *(const double*)(p + k * s);
      F->arg[i] = strided;
      strided += F->in_size[i];
    }
  }
  PyObject* outs[SCS_MAX_OUT];
  double scalars[SCS_MAX_OUT];
  double check;
  if (scs_outputs(F, outs, 1, 0) == NULL) return NULL;
  for (int j = 0; j < F->n_out; ++j)
    F->res[j] = outs[j] != NULL ? (double*)PyArray_DATA((PyArrayObject*)outs[j]) : &scalars[j];
  F->res[F->n_out] = &check;
  int status = F->eval(F->arg, F->res, F->iw, F->w, F->mem);
  if (status != 0 || !isfinite(check)) {
    for (int j = 0; j < F->n_out; ++j) Py_XDECREF(outs[j]);
    return scs_fall(F, args, nargs);  /* the Python call says what is not finite (or returns: it only overflowed) */
  }
  return scs_result(F, outs, scalars);
}

/* every argument (N, size) C-contiguous float64 with one N > 0, else the Python call */
static PyObject* scs_batch(scs_fn* F, PyObject* const* args, Py_ssize_t nargs) {
  npy_intp N = -1;
  const char* base[SCS_MAX_IN];
  for (int i = 0; i < F->n_in; ++i) {
    PyArrayObject* A = scs_f64(args[i], 2);
    if (A == NULL || PyArray_DIM(A, 1) != F->in_size[i] || !PyArray_IS_C_CONTIGUOUS(A)
        || (N >= 0 && PyArray_DIM(A, 0) != N) || PyArray_DIM(A, 0) == 0)
      return scs_fall(F, args, nargs);
    N = PyArray_DIM(A, 0);
    base[i] = PyArray_BYTES(A);
  }
  if (F->builder != NULL && N >= F->min_points) {  /* the first large batch: build the kernel (Python), once */
    PyObject* builder = F->builder;
    F->builder = NULL;
    PyObject* got = PyObject_CallObject(builder, NULL);
    Py_DECREF(builder);
    if (got == NULL) return NULL;
    unsigned long long kernel = PyLong_AsUnsignedLongLong(got);
    Py_DECREF(got);
    if (kernel == (unsigned long long)-1 && PyErr_Occurred()) return NULL;
    F->kernel = kernel ? (scs_kernel)(uintptr_t)kernel : NULL;
  }
  PyObject* outs[SCS_MAX_OUT];
  if (scs_outputs(F, outs, N, 1) == NULL) return NULL;
  double* out[SCS_MAX_OUT];
  for (int j = 0; j < F->n_out; ++j) out[j] = (double*)PyArray_DATA((PyArrayObject*)outs[j]);
  double check, total = 0.0;
  int status = 0, done = 0;
  if (F->kernel != NULL) {  /* 0: done; 1: too few points for a chunk, nothing written */
    const double* in[SCS_MAX_IN];
    for (int i = 0; i < F->n_in; ++i) in[i] = (const double*)base[i];
    done = F->kernel((scs_int)N, in, out, &total) == 0;
  }
  F->res[F->n_out] = &check;
  for (npy_intp k = 0; !done && k < N && status == 0; ++k) {
    for (int i = 0; i < F->n_in; ++i) F->arg[i] = (const double*)base[i] + k * F->in_size[i];
    for (int j = 0; j < F->n_out; ++j) F->res[j] = out[j] + k * F->out_size[j];
    status = F->eval(F->arg, F->res, F->iw, F->w, F->mem);
    total += check;
  }
  if (status != 0 || !isfinite(total)) {
    for (int j = 0; j < F->n_out; ++j) Py_DECREF(outs[j]);
    return scs_fall(F, args, nargs);
  }
  if (F->n_out == 1) return outs[0];
  return scs_result(F, outs, NULL);
}

static PyMethodDef scs_call_def = {"call", (PyCFunction)(void (*)(void))scs_call, METH_FASTCALL, NULL};

/* make(eval address, mem, in_sizes, out_shapes, (sz_arg, sz_res, sz_iw, sz_w), fallback[, builder, min_points]) -> the call */
static PyObject* scs_make(PyObject* self, PyObject* args) {
  unsigned long long address;
  int mem;
  PyObject *in_sizes, *out_shapes, *fallback;
  PyObject* builder = Py_None;
  long long min_points = 0;
  long long sz_arg, sz_res, sz_iw, sz_w;
  if (!PyArg_ParseTuple(args, "KiOO(LLLL)O|OL", &address, &mem, &in_sizes, &out_shapes, &sz_arg, &sz_res, &sz_iw, &sz_w,
                        &fallback, &builder, &min_points))
    return NULL;
  scs_fn* F = (scs_fn*)PyMem_Calloc(1, sizeof(scs_fn));
  if (F == NULL) return PyErr_NoMemory();
  PyObject* capsule = PyCapsule_New(F, NULL, scs_free);
  if (capsule == NULL) { PyMem_Free(F); return NULL; }
  F->eval = (scs_eval)(uintptr_t)address;
  F->kernel = NULL;
  if (builder != Py_None && min_points > 0) {
    Py_INCREF(builder);
    F->builder = builder;
    F->min_points = (npy_intp)min_points;
  }
  F->mem = mem;
  Py_INCREF(fallback);
  F->fallback = fallback;
  F->n_in = (int)PySequence_Size(in_sizes);
  F->n_out = (int)PySequence_Size(out_shapes);
  if (F->n_in < 1 || F->n_in > SCS_MAX_IN || F->n_out < 1 || F->n_out >= SCS_MAX_OUT
      || sz_arg < F->n_in || sz_res < F->n_out + 1) {
    PyErr_SetString(PyExc_ValueError, "native: unsupported number of inputs or outputs");
    Py_DECREF(capsule); return NULL;
  }
  npy_intp total_in = 0;
  for (int i = 0; i < F->n_in; ++i) {
    PyObject* v = PySequence_GetItem(in_sizes, i);
    F->in_size[i] = v ? PyLong_AsSsize_t(v) : -1;
    Py_XDECREF(v);
    if (F->in_size[i] < 1) { if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "native: bad input size");
                             Py_DECREF(capsule); return NULL; }
    total_in += F->in_size[i];
  }
  for (int j = 0; j < F->n_out; ++j) {
    PyObject* s = PySequence_GetItem(out_shapes, j);
    Py_ssize_t nd = s ? PySequence_Size(s) : -1;
    if (nd < 0 || nd > 2) { Py_XDECREF(s); if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "native: bad shape");
                            Py_DECREF(capsule); return NULL; }
    F->out_ndim[j] = (int)nd;
    F->out_size[j] = 1;
    for (Py_ssize_t k = 0; k < nd; ++k) {
      PyObject* v = PySequence_GetItem(s, k);
      F->out_dims[j][k] = v ? PyLong_AsSsize_t(v) : -1;
      Py_XDECREF(v);
      F->out_size[j] *= F->out_dims[j][k];
    }
    Py_DECREF(s);
    if (F->out_size[j] < 1) { if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "native: bad shape");
                              Py_DECREF(capsule); return NULL; }
  }
  F->arg = PyMem_Calloc((size_t)sz_arg, sizeof(double*));
  F->res = PyMem_Calloc((size_t)sz_res, sizeof(double*));
  F->iw = PyMem_Calloc((size_t)(sz_iw > 0 ? sz_iw : 1), sizeof(scs_int));
  F->w = PyMem_Calloc((size_t)(sz_w > 0 ? sz_w : 1), sizeof(double));
  F->strided = PyMem_Calloc((size_t)total_in, sizeof(double));
  if (!F->arg || !F->res || !F->iw || !F->w || !F->strided) { Py_DECREF(capsule); return PyErr_NoMemory(); }
  PyObject* fn = PyCFunction_New(&scs_call_def, capsule);
  Py_DECREF(capsule);
  return fn;
}

static PyMethodDef scs_make_def = {"make", scs_make, METH_VARARGS, NULL};

/* the entry point (ctypes.PyDLL): make(), after numpy's C API is imported */
PyObject* scara_sym_native_make(void) {
  if (PyArray_API == NULL && _import_array() < 0) return NULL;
  return PyCFunction_New(&scs_make_def, NULL);
}
"""
