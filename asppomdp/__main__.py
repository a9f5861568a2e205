import sys

from bt.cli.main import main

sys.exit(main())
