import sys

from warp_hand.cli import main

sys.exit(main(["train", *sys.argv[1:]]))
