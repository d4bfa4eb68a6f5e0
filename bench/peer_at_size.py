"""Runs the shared peer (../shared/peers/mpl_agg_pipe.py, matplotlib's Agg canvas piped to
ffmpeg) at another frame size: the peer draws at its module's W x H (1280x720), so this sets them
before running it unchanged. Used by bench/throughput for the 1080p ratio.

    /usr/bin/python3 peer_at_size.py PEERS_DIR WIDTH HEIGHT SKELETON.asf MOTION.amc OUT.mp4
"""
import os
import runpy
import sys

peers, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
sys.path.insert(0, peers)
import mpl_scene  # noqa: E402  (the peer's own module, found in PEERS_DIR)

mpl_scene.W, mpl_scene.H = width, height
script = os.path.join(peers, "mpl_agg_pipe.py")
sys.argv = [script] + sys.argv[4:]
runpy.run_path(script, run_name="__main__")
