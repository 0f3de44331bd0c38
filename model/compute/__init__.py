"""The compute backend: generated C, the compile cache, the vectorised kernels, batched runs.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`). The kernel source generator is
:func:`model.compute.kernel_source.kernel_source`: the package attribute ``kernel_source`` is
its module.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.compute.batch": ("DEFAULT_WORKERS", "BatchCostRunner", "CostBatch"),
    "model.compute.compiled": (
        "BUILD_TIMEOUT_S", "DEFAULT_FLAGS", "KERNELS", "RECORD_SUFFIX", "SINES", "SINE_HORNER",
        "SINE_POLYNOMIAL", "SINE_RANGE2", "STALE_BUILD_AGE_S", "STRICT_FLAGS", "CompileOptions",
        "CompilerWarning", "cache_dir", "clean_stale_builds", "compile_function",
        "compile_source", "generate_source", "library_path", "library_problem",
        "polynomial_sine_source", "record_path", "source_library_path"),
    "model.compute.cpu": ("ISAS", "VectorISA", "best_isa", "cpu_flags", "isa_by_name",
                          "vector_isas"),
    "model.compute.kernel_option": ("ARITHMETICS", "add_kernel_argument",
                                    "kernel_compile_options"),
    "model.compute.kernel_source": ("LANE_COUNTS", "KernelArithmetic", "KernelUnavailable"),
    "model.compute.simd": ("NARROW_COST", "LaneKernel", "aligned_zeros", "arithmetic_of",
                           "lane_build", "plan_groups", "prebuild"),
})
