"""``python -m tendrilsim`` runs the command line."""

import sys

try:
    from tendrilsim.cli import main
except KeyboardInterrupt:  # a Ctrl-C in the first milliseconds: no traceback either
    print("tendrilsim: interrupted; no output written", file=sys.stderr)
    raise SystemExit(130) from None

sys.exit(main())
