import sys

from thermobearing.cli import main

sys.exit(main())
