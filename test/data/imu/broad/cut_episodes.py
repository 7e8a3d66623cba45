#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Cut the four rest -> motion -> rest episodes of BROAD trial 14 out of the dataset's .mat.

Usage: cut_episodes.py TRIAL.mat OUT_DIR
Writes OUT_DIR/broad14_episode{1..4}.csv (plain text; README.md gives the gzip step).
Needs scipy (Debian: python3-scipy). The episode bounds are sample indices of the trial
(t = index / sampling_rate): each runs from the middle of one rest to the middle of the
next; the first starts 10 s before its motion and the last ends 10 s after it.
"""
import hashlib
import sys

import scipy.io

TRIAL_SHA256 = "3e2e18cc1acbd7f9680d4333660484808bac10382a77c41d9089e66bd8132e13"
EPISODES = [(9170, 22060), (22061, 30982), (30983, 39694), (39695, 50038)]  # inclusive
HEADER = ("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,"
          "omc_pos_x_m,omc_pos_y_m,omc_pos_z_m,omc_quat_w,omc_quat_x,omc_quat_y,omc_quat_z,movement")


def main(mat_path, out_dir):
    with open(mat_path, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    if digest != TRIAL_SHA256:
        sys.exit("%s: sha256 %s, expected %s (BROAD trial 14, commit afbaa4d)" % (mat_path, digest, TRIAL_SHA256))
    m = scipy.io.loadmat(mat_path)
    rate = float(m["sampling_rate"][0, 0])
    gyr, acc, pos, quat, mov = m["imu_gyr"], m["imu_acc"], m["opt_pos"], m["opt_quat"], m["movement"]
    for number, (first, last) in enumerate(EPISODES, start=1):
        path = "%s/broad14_episode%d.csv" % (out_dir, number)
        with open(path, "w") as out:
            out.write(HEADER + "\n")
            for i in range(first, last + 1):
                cells = ["%.4f" % (i / rate)]
                cells += ["%.6f" % x for x in gyr[i]]   # rad/s, sensor frame
                cells += ["%.5f" % x for x in acc[i]]   # m/s^2, gravity included
                cells += ["%.6f" % x for x in pos[i]]   # m, lab frame, z up
                cells += ["%.7f" % x for x in quat[i]]  # w x y z, sensor -> ENU
                cells.append("%d" % mov[i, 0])
                out.write(",".join(cells) + "\n")
        print("%s: samples %d-%d (%d rows)" % (path, first, last, last - first + 1))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
