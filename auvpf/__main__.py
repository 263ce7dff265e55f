"""``python -m auvpf``: the same as the ``auvpf`` command (:mod:`auvpf.cli`)."""

from auvpf.cli import main

__all__: list[str] = []

if __name__ == "__main__":
    main(prog_name="auvpf")
