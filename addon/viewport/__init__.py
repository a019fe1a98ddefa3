"""The 3D view's Rendered mode: session.py renders off the UI thread, draw.py puts it on screen."""
