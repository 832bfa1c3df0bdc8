(define (problem costeer-task) (:domain costeer)
  (:objects
    o-edan-arm - t-manipulator
    o-lab-microwave - t-microwave)
  (:init
    (p-enclosed o-lab-microwave)
    (p-free o-edan-arm))
  (:goal (not (p-enclosed o-lab-microwave))))
