# What people may call the catalogue's objects in a question (read by the QA
# service's parser, components/qa/core/question_vocabulary.cc; validated at load).
#
# categories: a map keyed by catalogue category (deploy/catalogue.yaml). Every
# catalogue category is always accepted by its own name and its regular plural
# (pen -> pens, box -> boxes, battery -> batteries); list here only what is extra.
#   singular  optional: how to say one of them when not the name ("pair of scissors");
#             also accepted in questions
#   plural    optional: the irregular plural ("mice"); also accepted
#   aliases   optional: other names, singular or plural, lower case letters and
#             spaces. A one- or many-word alias also gets its regular plural
#             (last word), unless it already ends in "s". An alias may name one
#             category only, and never another category's name.
version: 1
categories:
  book:
    aliases: [hardcover, paperback, textbook]
  bottle:
    aliases: [water bottle, plastic bottle, flask]
  calculator:
    aliases: [pocket calculator]
  can:
    aliases: [tin can, soda can, drink can, tin]
  clock:
    aliases: [alarm clock, table clock]
  cup:
    aliases: [mug, coffee cup, tea cup, teacup]
  eraser:
    aliases: [rubber, pencil eraser]
  key:
    aliases: [door key, house key]
  keyboard:
    aliases: [computer keyboard]
  mouse:
    plural: mice
    aliases: [computer mouse, computer mice]
  notebook:
    aliases: [notepad, note book, exercise book, jotter]
  pen:
    aliases: [ballpoint, ballpoint pen, ball pen, biro]
  phone:
    aliases: [cellphone, cell phone, mobile phone, mobile, smartphone, telephone]
  scissors:
    singular: pair of scissors
    plural: pairs of scissors
  screwdriver:
    aliases: [screw driver]
  wallet:
    aliases: [purse, billfold]
