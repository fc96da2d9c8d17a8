# Question templates for mqa (simulation/questions/question_templates.h).
# Data, validated at load: an unknown key, a missing field or a placeholder
# that does not fit the template's type is an error naming the key.
#
# nouns: one entry per catalogue category.
#   singular / plural: the noun phrase ("pair of scissors" / "pairs of scissors").
#   article: "a" or "an" (default "a").
#   aliases: other singular phrases the parser accepts (never generated).
# templates: one per question program type, each with several phrasings.
#   Placeholders: {a A} = article + singular of A, {A} = singular of A,
#   {A+} = plural of A; the same with B. EXIST and COUNT and SPATIAL_WHAT use A,
#   SPATIAL_YESNO uses A and B.
version: 1
# nouns: the 16 categories of deploy/catalogue.yaml.
nouns:
  book: {singular: book, plural: books}
  bottle: {singular: bottle, plural: bottles}
  calculator: {singular: calculator, plural: calculators}
  can: {singular: can, plural: cans}
  clock: {singular: clock, plural: clocks}
  cup: {singular: cup, plural: cups}
  eraser: {singular: eraser, plural: erasers, article: an}
  key: {singular: key, plural: keys}
  keyboard: {singular: keyboard, plural: keyboards}
  mouse: {singular: mouse, plural: mice, aliases: [computer mouse]}
  notebook: {singular: notebook, plural: notebooks}
  pen: {singular: pen, plural: pens}
  phone: {singular: phone, plural: phones}
  scissors: {singular: pair of scissors, plural: pairs of scissors, aliases: [scissors]}
  screwdriver: {singular: screwdriver, plural: screwdrivers}
  wallet: {singular: wallet, plural: wallets}
templates:
  - id: exist
    type: EXIST
    phrasings:
      - "Is there {a A} in the bin?"
      - "Is there {a A} anywhere in the bin?"
      - "Does the bin contain {a A}?"
  - id: count
    type: COUNT
    phrasings:
      - "How many {A+} are there in the bin?"
      - "How many {A+} are in the bin?"
      - "What is the number of {A+} in the bin?"
  - id: spatial_yesno
    type: SPATIAL_YESNO
    phrasings:
      - "Is there {a A} under the {B}?"
      - "Is there {a A} below the {B}?"
      - "Is the {B} on top of {a A}?"
  - id: spatial_what
    type: SPATIAL_WHAT
    phrasings:
      - "What is under the {A}?"
      - "What is below the {A}?"
      - "What lies beneath the {A}?"
