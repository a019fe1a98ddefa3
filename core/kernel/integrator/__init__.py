"""The path tracer as compiled kernels: one thread traces whole paths (megakernel.py)."""
