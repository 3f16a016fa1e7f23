"""``python -m pkm_dhj.viewer --serve``: the meshcat server process (see :mod:`pkm_dhj.viewer.server`)."""

from .server import serve

if __name__ == "__main__":
    serve()
