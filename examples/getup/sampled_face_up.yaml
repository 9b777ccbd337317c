# Step 1 of docs/getup.md "Predictive sampling": the receding-horizon plan from lying pose 101 around
# examples/getup/guide_face_up.yaml (24 samples, horizon 5, sigma 0.25 rad, seed 0); the same search is
# gaitlab getup-sample --start face_up --guide examples/getup/guide_face_up.yaml --poses 101 --samples 24 --horizon 5 --sigma 0.25
# Chaotic: it stood from pose 101 as searched, not when replayed (docs/getup.md).
{
 "robot": "tulip",
 "motion": "keyframes",
 "name": "getup_face_up",
 "description": "Get up (gaitlab getup-sample).",
 "starts_from": "face_up",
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
    -89.73,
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
    "left_hip_roll": 6.568,
    "left_hip_pitch": -52.088,
    "left_knee": 31.536,
    "left_ankle_pitch": 1.648,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -6.568,
    "right_hip_pitch": -52.088,
    "right_knee": 31.536,
    "right_ankle_pitch": 1.648,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -82.717,
    "right_shoulder_pitch": -82.717,
    "head_yaw": 0.0,
    "head_pitch": 9.711
   },
   "torso_rpy_deg": [
    0,
    -66.24,
    0
   ],
   "contacts": [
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
    "left_hip_roll": -0.755,
    "left_hip_pitch": -75.931,
    "left_knee": 3.102,
    "left_ankle_pitch": -16.068,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 0.755,
    "right_hip_pitch": -75.931,
    "right_knee": 3.102,
    "right_ankle_pitch": -16.068,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -112.75,
    "right_shoulder_pitch": -112.75,
    "head_yaw": 0.0,
    "head_pitch": -10.284
   },
   "torso_rpy_deg": [
    0,
    -31.17,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 44.994,
    "left_hip_pitch": -89.168,
    "left_knee": 12.408,
    "left_ankle_pitch": -22.519,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -44.994,
    "right_hip_pitch": -89.168,
    "right_knee": 12.408,
    "right_ankle_pitch": -22.519,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -96.889,
    "right_shoulder_pitch": -96.889,
    "head_yaw": 0.0,
    "head_pitch": 30.123
   },
   "torso_rpy_deg": [
    0,
    -6.11,
    0
   ],
   "contacts": [
    "right_thigh"
   ]
  },
  {
   "name": "knot 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 15.277,
    "left_hip_pitch": -100.563,
    "left_knee": 12.256,
    "left_ankle_pitch": -15.446,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -15.277,
    "right_hip_pitch": -100.563,
    "right_knee": 12.256,
    "right_ankle_pitch": -15.446,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -93.306,
    "right_shoulder_pitch": -93.306,
    "head_yaw": 0.0,
    "head_pitch": 32.311
   },
   "torso_rpy_deg": [
    0,
    2.25,
    0
   ],
   "contacts": [
    "left_foot",
    "left_thigh",
    "right_foot",
    "right_thigh"
   ]
  },
  {
   "name": "knot 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 9.726,
    "left_hip_pitch": -95.417,
    "left_knee": 4.973,
    "left_ankle_pitch": -9.855,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -9.726,
    "right_hip_pitch": -95.417,
    "right_knee": 4.973,
    "right_ankle_pitch": -9.855,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -52.458,
    "right_shoulder_pitch": -52.458,
    "head_yaw": 0.0,
    "head_pitch": 50.948
   },
   "torso_rpy_deg": [
    0,
    0.33,
    0
   ],
   "contacts": [
    "left_foot",
    "left_thigh",
    "right_foot",
    "right_thigh"
   ]
  },
  {
   "name": "knot 6",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -21.355,
    "left_hip_pitch": -134.994,
    "left_knee": 59.431,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 21.355,
    "right_hip_pitch": -134.994,
    "right_knee": 59.431,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -12.505,
    "right_shoulder_pitch": -12.505,
    "head_yaw": 0.0,
    "head_pitch": 6.64
   },
   "torso_rpy_deg": [
    0,
    13.69,
    0
   ],
   "contacts": [
    "left_arm",
    "right_arm"
   ]
  },
  {
   "name": "knot 7",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 10.086,
    "left_hip_pitch": -129.79,
    "left_knee": 106.705,
    "left_ankle_pitch": -31.588,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -10.086,
    "right_hip_pitch": -129.79,
    "right_knee": 106.705,
    "right_ankle_pitch": -31.588,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 51.914,
    "right_shoulder_pitch": 51.914,
    "head_yaw": 0.0,
    "head_pitch": 53.805
   },
   "torso_rpy_deg": [
    0,
    -21.86,
    0
   ],
   "contacts": [
    "left_arm",
    "right_arm"
   ]
  },
  {
   "name": "knot 8",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 2.213,
    "left_hip_pitch": -62.717,
    "left_knee": 149.994,
    "left_ankle_pitch": -21.446,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -2.213,
    "right_hip_pitch": -62.717,
    "right_knee": 149.994,
    "right_ankle_pitch": -21.446,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 56.708,
    "right_shoulder_pitch": 56.708,
    "head_yaw": 0.0,
    "head_pitch": 59.994
   },
   "torso_rpy_deg": [
    0,
    -59.9,
    0
   ],
   "contacts": [
    "left_arm",
    "right_arm"
   ]
  },
  {
   "name": "knot 9",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -5.293,
    "left_hip_pitch": -123.4,
    "left_knee": 149.994,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 5.293,
    "right_hip_pitch": -123.4,
    "right_knee": 149.994,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -13.491,
    "right_shoulder_pitch": -13.491,
    "head_yaw": 0.0,
    "head_pitch": 55.42
   },
   "torso_rpy_deg": [
    0,
    -5.3,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot",
    "torso"
   ]
  },
  {
   "name": "knot 10",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 2.546,
    "left_hip_pitch": -124.443,
    "left_knee": 144.112,
    "left_ankle_pitch": -47.266,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -2.546,
    "right_hip_pitch": -124.443,
    "right_knee": 144.112,
    "right_ankle_pitch": -47.266,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": 64.001,
    "right_shoulder_pitch": 64.001,
    "head_yaw": 0.0,
    "head_pitch": 43.981
   },
   "torso_rpy_deg": [
    0,
    10.01,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 11",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 10.726,
    "left_hip_pitch": -68.37,
    "left_knee": 106.433,
    "left_ankle_pitch": -47.652,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -10.726,
    "right_hip_pitch": -68.37,
    "right_knee": 106.433,
    "right_ankle_pitch": -47.652,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -24.064,
    "right_shoulder_pitch": -24.064,
    "head_yaw": 0.0,
    "head_pitch": 16.382
   },
   "torso_rpy_deg": [
    0,
    -6.34,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 12",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 4.655,
    "left_hip_pitch": -53.73,
    "left_knee": 111.747,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -4.655,
    "right_hip_pitch": -53.73,
    "right_knee": 111.747,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -47.733,
    "right_shoulder_pitch": -47.733,
    "head_yaw": 0.0,
    "head_pitch": -2.816
   },
   "torso_rpy_deg": [
    0,
    -9.92,
    0
   ],
   "contacts": [
    "left_foot",
    "right_foot"
   ]
  },
  {
   "name": "knot 13",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -60.0,
    "left_knee": 120.0,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -60.0,
    "right_knee": 120.0,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -60.0,
    "right_shoulder_pitch": -60.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    13.7,
    0
   ],
   "contacts": [
    "right_foot"
   ]
  },
  {
   "name": "knot 14",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 0.0,
    "left_hip_pitch": -60.0,
    "left_knee": 120.0,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -0.0,
    "right_hip_pitch": -60.0,
    "right_knee": 120.0,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -60.0,
    "right_shoulder_pitch": -60.0,
    "head_yaw": 0.0,
    "head_pitch": 0.0
   },
   "torso_rpy_deg": [
    0,
    27.54,
    0
   ],
   "contacts": [
    "left_foot"
   ]
  },
  {
   "name": "knot 15",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 12.101,
    "left_hip_pitch": -65.23,
    "left_knee": 127.484,
    "left_ankle_pitch": -59.994,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -12.101,
    "right_hip_pitch": -65.23,
    "right_knee": 127.484,
    "right_ankle_pitch": -59.994,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -57.958,
    "right_shoulder_pitch": -57.958,
    "head_yaw": 0.0,
    "head_pitch": 10.011
   },
   "torso_rpy_deg": [
    0,
    70.69,
    0
   ],
   "contacts": [
    "right_arm"
   ]
  },
  {
   "name": "knot 16",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": 1.309,
    "left_hip_pitch": -59.128,
    "left_knee": 111.754,
    "left_ankle_pitch": -53.097,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": -1.309,
    "right_hip_pitch": -59.128,
    "right_knee": 111.754,
    "right_ankle_pitch": -53.097,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -55.657,
    "right_shoulder_pitch": -55.657,
    "head_yaw": 0.0,
    "head_pitch": -18.083
   },
   "torso_rpy_deg": [
    0,
    94.28,
    0
   ],
   "contacts": [
    "left_arm",
    "right_arm",
    "right_thigh"
   ]
  },
  {
   "name": "knot 17",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -24.994,
    "left_hip_pitch": -49.617,
    "left_knee": 108.234,
    "left_ankle_pitch": -53.321,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 24.994,
    "right_hip_pitch": -49.617,
    "right_knee": 108.234,
    "right_ankle_pitch": -53.321,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -47.357,
    "right_shoulder_pitch": -47.357,
    "head_yaw": 0.0,
    "head_pitch": 17.044
   },
   "torso_rpy_deg": [
    0,
    101.84,
    0
   ],
   "contacts": [
    "head",
    "left_arm",
    "left_foot",
    "left_thigh",
    "right_arm",
    "right_foot",
    "right_thigh"
   ]
  },
  {
   "name": "knot 18",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_yaw": 0.0,
    "left_hip_roll": -15.22,
    "left_hip_pitch": -70.469,
    "left_knee": 53.776,
    "left_ankle_pitch": -26.011,
    "left_ankle_roll": 0.0,
    "right_hip_yaw": 0.0,
    "right_hip_roll": 15.22,
    "right_hip_pitch": -70.469,
    "right_knee": 53.776,
    "right_ankle_pitch": -26.011,
    "right_ankle_roll": 0.0,
    "left_shoulder_pitch": -13.025,
    "right_shoulder_pitch": -13.025,
    "head_yaw": 0.0,
    "head_pitch": 27.995
   },
   "torso_rpy_deg": [
    0,
    116.31,
    0
   ],
   "contacts": [
    "head",
    "left_foot",
    "right_foot"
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
    92.39,
    0
   ],
   "contacts": [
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
  },
  {
   "name": "knot 23",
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
   "name": "knot 24",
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