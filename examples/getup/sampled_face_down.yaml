# Step 1 of docs/getup.md "Predictive sampling": the receding-horizon plan from lying pose 101 around
# examples/getup/guide_face_down.yaml (24 samples, horizon 5, sigma 0.25 rad, seed 0); the same search is
# gaitlab getup-sample --start face_down --guide examples/getup/guide_face_down.yaml --poses 101 --samples 24 --horizon 5 --sigma 0.25
# Chaotic: it stood from pose 101 as searched, not when replayed (docs/getup.md).
{
 "robot": "tulip",
 "motion": "keyframes",
 "name": "getup_face_down",
 "description": "Get up (gaitlab getup-sample).",
 "starts_from": "face_down",
 "dynamics": "simulated",
 "keyframes": [
  {
   "name": "knot 0",
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": 0.0,
    "left_knee": 0.0,
    "left_ankle_pitch": 0.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": 0.0,
    "right_knee": 0.0,
    "right_ankle_pitch": 0.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    91.08,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -24.994,
    "left_hip_pitch": -75.325,
    "left_knee": 54.458,
    "left_ankle_pitch": 2.566,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 24.994,
    "right_hip_pitch": -75.325,
    "right_knee": 54.458,
    "right_ankle_pitch": 2.566,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -18.797,
    "right_shoulder_pitch": -18.797,
    "head_yaw": 0.0,
    "head_pitch": 9.769
   },
   "torso_rpy_deg": [
    0,
    111.32,
    0
   ],
   "contacts": [
    "head",
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -4.543,
    "left_hip_pitch": -134.994,
    "left_knee": 92.303,
    "left_ankle_pitch": 10.782,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 4.543,
    "right_hip_pitch": -134.994,
    "right_knee": 92.303,
    "right_ankle_pitch": 10.782,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -22.529,
    "right_shoulder_pitch": -22.529,
    "head_yaw": 0.0,
    "head_pitch": 9.144
   },
   "torso_rpy_deg": [
    0,
    123.7,
    0
   ],
   "contacts": [
    "head",
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -10.941,
    "left_hip_pitch": -134.994,
    "left_knee": 146.761,
    "left_ankle_pitch": -6.568,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 10.941,
    "right_hip_pitch": -134.994,
    "right_knee": 146.761,
    "right_ankle_pitch": -6.568,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 19.276,
    "right_shoulder_pitch": 19.276,
    "head_yaw": 0.0,
    "head_pitch": 36.336
   },
   "torso_rpy_deg": [
    0,
    105.95,
    0
   ],
   "contacts": [
    "head",
    "left_shank",
    "right_shank"
   ]
  },
  {
   "name": "knot 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 43.517,
    "left_hip_pitch": -59.675,
    "left_knee": 148.547,
    "left_ankle_pitch": -16.272,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -43.517,
    "right_hip_pitch": -59.675,
    "right_knee": 148.547,
    "right_ankle_pitch": -16.272,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -24.645,
    "right_shoulder_pitch": -24.645,
    "head_yaw": 0.0,
    "head_pitch": 6.389
   },
   "torso_rpy_deg": [
    0,
    40.78,
    0
   ],
   "contacts": [
    "right_shank"
   ]
  },
  {
   "name": "knot 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 39.389,
    "left_hip_pitch": -91.41,
    "left_knee": 138.833,
    "left_ankle_pitch": -6.257,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -39.389,
    "right_hip_pitch": -91.41,
    "right_knee": 138.833,
    "right_ankle_pitch": -6.257,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -9.672,
    "right_shoulder_pitch": -9.672,
    "head_yaw": 0.0,
    "head_pitch": -44.994
   },
   "torso_rpy_deg": [
    0,
    8.13,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 6",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 17.111,
    "left_hip_pitch": -101.353,
    "left_knee": 114.529,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -17.111,
    "right_hip_pitch": -101.353,
    "right_knee": 114.529,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -97.737,
    "right_shoulder_pitch": -97.737,
    "head_yaw": 0.0,
    "head_pitch": -44.994
   },
   "torso_rpy_deg": [
    0,
    31.81,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 7",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -24.994,
    "left_hip_pitch": -134.994,
    "left_knee": 78.407,
    "left_ankle_pitch": -16.989,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 24.994,
    "right_hip_pitch": -134.994,
    "right_knee": 78.407,
    "right_ankle_pitch": -16.989,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -57.09,
    "right_shoulder_pitch": -57.09,
    "head_yaw": 0.0,
    "head_pitch": -36.105
   },
   "torso_rpy_deg": [
    0,
    90.6,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 8",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 29.458,
    "left_hip_pitch": -123.856,
    "left_knee": 110.987,
    "left_ankle_pitch": -33.021,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -29.458,
    "right_hip_pitch": -123.856,
    "right_knee": 110.987,
    "right_ankle_pitch": -33.021,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 2.005,
    "right_shoulder_pitch": 2.005,
    "head_yaw": 0.0,
    "head_pitch": 7.931
   },
   "torso_rpy_deg": [
    0,
    88.36,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 9",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -0.304,
    "left_hip_pitch": -102.467,
    "left_knee": 72.529,
    "left_ankle_pitch": 2.663,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 0.304,
    "right_hip_pitch": -102.467,
    "right_knee": 72.529,
    "right_ankle_pitch": 2.663,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -55.081,
    "right_shoulder_pitch": -55.081,
    "head_yaw": 0.0,
    "head_pitch": 2.541
   },
   "torso_rpy_deg": [
    0,
    118.38,
    0
   ],
   "contacts": [
    "left_arm"
   ]
  },
  {
   "name": "knot 10",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 30.272,
    "left_hip_pitch": -59.953,
    "left_knee": 18.071,
    "left_ankle_pitch": -11.243,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -30.272,
    "right_hip_pitch": -59.953,
    "right_knee": 18.071,
    "right_ankle_pitch": -11.243,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -102.496,
    "right_shoulder_pitch": -102.496,
    "head_yaw": 0.0,
    "head_pitch": -1.037
   },
   "torso_rpy_deg": [
    0,
    117.32,
    0
   ],
   "contacts": [
    "head",
    "left_arm",
    "left_foot",
    "right_arm",
    "right_foot"
   ]
  },
  {
   "name": "knot 11",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 32.241,
    "left_hip_pitch": -50.649,
    "left_knee": 26.244,
    "left_ankle_pitch": 0.444,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -32.241,
    "right_hip_pitch": -50.649,
    "right_knee": 26.244,
    "right_ankle_pitch": 0.444,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -72.399,
    "right_shoulder_pitch": -72.399,
    "head_yaw": 0.0,
    "head_pitch": -24.511
   },
   "torso_rpy_deg": [
    0,
    114.51,
    0
   ],
   "contacts": [
    "left_arm",
    "left_foot",
    "right_arm",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 12",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 21.462,
    "left_hip_pitch": -103.684,
    "left_knee": 54.229,
    "left_ankle_pitch": -4.431,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -21.462,
    "right_hip_pitch": -103.684,
    "right_knee": 54.229,
    "right_ankle_pitch": -4.431,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -89.968,
    "right_shoulder_pitch": -89.968,
    "head_yaw": 0.0,
    "head_pitch": -18.289
   },
   "torso_rpy_deg": [
    0,
    121.07,
    0
   ],
   "contacts": [
    "head",
    "left_arm",
    "left_foot",
    "right_arm",
    "torso"
   ]
  },
  {
   "name": "knot 13",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -90.0,
    "left_knee": 40.0,
    "left_ankle_pitch": -10.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -90.0,
    "right_knee": 40.0,
    "right_ankle_pitch": -10.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -60.0,
    "right_shoulder_pitch": -60.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    131.16,
    0
   ],
   "contacts": [
    "head",
    "left_arm",
    "left_foot",
    "right_arm",
    "right_foot"
   ]
  },
  {
   "name": "knot 14",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -4.592,
    "left_hip_pitch": -69.718,
    "left_knee": 60.46,
    "left_ankle_pitch": -9.463,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 4.592,
    "right_hip_pitch": -69.718,
    "right_knee": 60.46,
    "right_ankle_pitch": -9.463,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -56.504,
    "right_shoulder_pitch": -56.504,
    "head_yaw": 0.0,
    "head_pitch": 22.425
   },
   "torso_rpy_deg": [
    0,
    111.99,
    0
   ],
   "contacts": [
    "head",
    "left_arm",
    "left_foot",
    "right_arm",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 15",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.13,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 16",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 17",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 18",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 19",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 20",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 21",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  },
  {
   "name": "knot 22",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -15.0,
    "left_knee": 30.0,
    "left_ankle_pitch": -15.0,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -15.0,
    "right_knee": 30.0,
    "right_ankle_pitch": -15.0,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 0.0,
    "right_shoulder_pitch": 0.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    92.11,
    0
   ],
   "contacts": [
    "left_thigh",
    "right_thigh",
    "torso"
   ]
  }
 ]
}