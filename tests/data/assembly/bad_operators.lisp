;; A malformed operator file: INSERT asks for a requirement the planner does not know.
(OPERATOR INSERT
  (ARGUMENTS OBJ1 OBJ2)
  (REQUIRES (HELD OBJ1) (LEVITATING OBJ2)))
