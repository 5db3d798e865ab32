"""``python -m ilcourse``: see :mod:`ilcourse.cli`."""

from .cli import main

raise SystemExit(main())
