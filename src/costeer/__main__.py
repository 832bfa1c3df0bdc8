import sys

from costeer.cli import main

sys.exit(main())
