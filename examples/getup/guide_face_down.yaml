# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# The postures the predictive sampling perturbs first (docs/getup.md, "Predictive sampling").
{
 "robot": "tulip",
 "motion": "keyframes",
 "name": "guide_face_down",
 "description": "Guide of gaitlab getup-sample from lying face down: each posture held for knots of 0.3 s (not a motion to play: its contacts and torso are placeholders).",
 "starts_from": "face_down",
 "dynamics": "simulated",
 "keyframes": [
  {
   "name": "lying",
   "torso_rpy_deg": [
    0,
    90,
    0
   ],
   "contacts": [
    "torso"
   ]
  },
  {
   "name": "knees under the chest 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": 0,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "knees under the chest 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": 0,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "knees under the chest 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": 0,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "knees under the chest 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": 0,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "knees under the chest 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": 0,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "legs straight 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 0,
    "ankle_pitch": 15,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "legs straight 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 0,
    "ankle_pitch": 15,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 6",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "lift the torso 7",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -90,
    "knee": 40,
    "ankle_pitch": -10,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "standing 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 6",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 7",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  },
  {
   "name": "standing 8",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -15,
    "knee": 30,
    "ankle_pitch": -15,
    "shoulder_pitch": 0
   }
  }
 ]
}
