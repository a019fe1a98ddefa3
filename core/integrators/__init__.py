from .path import PathTracer

__all__ = ["PathTracer"]
