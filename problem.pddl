(define (problem costeer-task) (:domain costeer)
  (:objects
    o-edan-arm - t-manipulator
    o-lab-table - t-table
    o-lab-microwave - t-microwave
    o-red-mug - t-mug)
  (:init
    (p-enclosed o-lab-microwave)
    (p-free o-edan-arm)
    (p-on o-red-mug o-lab-table))
  (:goal (p-on o-red-mug o-lab-microwave)))
