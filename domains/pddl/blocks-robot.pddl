; The blocks world of the planning literature: the robot's arm and its four operators.
(define (domain blocks-robot)
  (:requirements :strips :typing :equality)
  (:types block)
  (:predicates (on ?x - block ?y - block)   ; ?x stands on ?y
               (ontable ?x - block)         ; ?x stands on the table
               (clear ?x - block)           ; nothing stands on ?x and it is not held
               (handempty)                  ; the hand holds nothing
               (holding ?x - block))        ; the hand holds ?x

  (:action pick-up
    :parameters (?x - block)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))

  (:action put-down
    :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))

  (:action stack
    :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y) (not (= ?x ?y)))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))

  (:action unstack
    :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
