"""The compute backend: generated C, the compile cache, the vectorised kernels, batched runs."""
