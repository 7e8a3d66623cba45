#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Ends a recorded pass whose bag has a START but no END (a killed recorder).

A recorder that is killed leaves `<name>.bag.active` without the pass's END: once repaired with
`rosbag reindex`, the bag is readable, but `soilbin fuse`, `twin` and `compare` refuse it ("no
complete pass"). This appends the END the recorder itself would have written when it could not
wait for one: the START's pass, tool and set-points, reason `end_missing: <why>`, stamped at the
bag's last message, so that the partial pass is usable and says what happened. A bag that
already ends its pass is left as it is.

    scripts/close_pass_bag.py BAG [--why TEXT]
Exit status: 0 the bag ends its pass (now or before), 1 not a recorded pass, 2 bad command line.
"""
import argparse
import copy
import sys

import rosbag
import rospy

EVENTS = "/run/events"
START, END = 0, 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("bag", help="repaired bag of one pass (rosbag reindex)")
    parser.add_argument("--why", default="the recorder was killed before the pass's END; closed by "
                        "scripts/close_pass_bag.py", help="text after 'end_missing: ' in the END's reason")
    args = parser.parse_args()
    try:
        with rosbag.Bag(args.bag) as bag:
            start, ended, last_time = None, False, None
            for topic, msg, t in bag.read_messages():
                last_time = t if last_time is None or t > last_time else last_time
                if topic != EVENTS:
                    continue
                if msg.type == START and start is None:
                    start = msg
                elif msg.type == END and start is not None and msg.pass_id == start.pass_id:
                    ended = True
    except (rosbag.ROSBagException, OSError) as e:
        sys.stderr.write("close_pass_bag: %s: cannot read the bag (%s); repair it with 'rosbag reindex' first\n"
                         % (args.bag, e))
        return 1
    if start is None:
        sys.stderr.write("close_pass_bag: %s: no START on %s (not a recorded pass)\n" % (args.bag, EVENTS))
        return 1
    if ended:
        print("close_pass_bag: %s: pass %d already has its END; left as it is" % (args.bag, start.pass_id))
        return 0
    end = copy.deepcopy(start)  # the bag's own RunEvent type: no generated message module needed
    end.type = END
    end.header.stamp = rospy.Time(last_time.secs, last_time.nsecs)
    end.reason = "end_missing: " + args.why
    with rosbag.Bag(args.bag, "a") as bag:
        bag.write(EVENTS, end, last_time)
    print("close_pass_bag: %s: pass %d ended at its last message (%.3f s after START): %s"
          % (args.bag, start.pass_id, (last_time - start.header.stamp).to_sec(), end.reason))
    return 0


if __name__ == "__main__":
    sys.exit(main())
