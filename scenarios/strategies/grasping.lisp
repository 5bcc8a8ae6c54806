;;; Grasping strategies (thesis V.5.2). Format: docs/strategies.md. The REFERENCE of a grasping
;;; strategy is the hand at the chosen grasp: X across the fingers, Z up.

(STRATEGY GRASP-AND-RECENTER (OBJ)
  (DOC "Grasp with the hand turned 90 degrees, open, turn back and grasp again: centers OBJ (V.5.2).")
  (TYPE (OBJ PART))
  (FIRST : (MOVE G)
    SUCH-THAT (CONTACT HAND OBJ))
  (RELEASE : (MOVE G)
    SUCH-THAT (FREE-TO-ROTATE HAND))
  (TURN : (CHANGE R BY (DEGREE 90))
    SUCH-THAT (FREE-TO-ROTATE HAND))
  (SECOND : (MOVE G)
    SUCH-THAT (CONTACT HAND OBJ)))

(STRATEGY TAP-TO-LOCALIZE (OBJ STOP)
  (DOC "Tap an end of OBJ, held along its free direction, against STOP to fix its position (V.5.2).")
  (TYPE (OBJ PART) (STOP PART))
  (TAP : (CHANGE X WHILE (XFORCE < "detect-contact"))
    SUCH-THAT (CONTACT OBJ STOP))
  (SAVE : (SETQ X1 XPOS))
  (BACK : (CHANGE X)
    SUCH-THAT (FREE-TO-MOVE OBJ X)))
