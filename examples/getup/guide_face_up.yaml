# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# The postures the predictive sampling perturbs first (docs/getup.md, "Predictive sampling").
{
 "robot": "tulip",
 "motion": "keyframes",
 "name": "guide_face_up",
 "description": "Guide of gaitlab getup-sample from lying face up: each posture held for knots of 0.3 s (not a motion to play: its contacts and torso are placeholders).",
 "starts_from": "face_up",
 "dynamics": "simulated",
 "keyframes": [
  {
   "name": "lying",
   "torso_rpy_deg": [
    0,
    -90,
    0
   ],
   "contacts": [
    "torso"
   ]
  },
  {
   "name": "sit up 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -100,
    "knee": 0,
    "ankle_pitch": 0,
    "shoulder_pitch": -90
   }
  },
  {
   "name": "sit up 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -100,
    "knee": 0,
    "ankle_pitch": 0,
    "shoulder_pitch": -90
   }
  },
  {
   "name": "sit up 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -100,
    "knee": 0,
    "ankle_pitch": 0,
    "shoulder_pitch": -90
   }
  },
  {
   "name": "sit up 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -100,
    "knee": 0,
    "ankle_pitch": 0,
    "shoulder_pitch": -90
   }
  },
  {
   "name": "sit up 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -100,
    "knee": 0,
    "ankle_pitch": 0,
    "shoulder_pitch": -90
   }
  },
  {
   "name": "hands back, feet in 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": -60,
    "shoulder_pitch": 60
   }
  },
  {
   "name": "hands back, feet in 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": -60,
    "shoulder_pitch": 60
   }
  },
  {
   "name": "hands back, feet in 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": -60,
    "shoulder_pitch": 60
   }
  },
  {
   "name": "hands back, feet in 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": -60,
    "shoulder_pitch": 60
   }
  },
  {
   "name": "hands back, feet in 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 30
   },
   "symmetric_deg": {
    "hip_pitch": -135,
    "knee": 150,
    "ankle_pitch": -60,
    "shoulder_pitch": 60
   }
  },
  {
   "name": "squat 1",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 2",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 3",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 4",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 5",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 6",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
    "shoulder_pitch": -60
   }
  },
  {
   "name": "squat 7",
   "duration_s": 0.3,
   "joints_deg": {
    "left_hip_roll": 0,
    "right_hip_roll": 0,
    "head_pitch": 0
   },
   "symmetric_deg": {
    "hip_pitch": -60,
    "knee": 120,
    "ankle_pitch": -60,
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
